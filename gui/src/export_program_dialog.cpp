#include "export_program_dialog.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <functional>

#include "afford/session/program_export.hpp"
#include "panels.hpp"

namespace afford::gui {

namespace {

// One editor per declared parameter and a reader giving "KEY=VALUE", or "" for the default.
std::function<std::string()> addParameterEditor(QFormLayout* form, const ParameterSpec& spec) {
  QWidget* editor = nullptr;
  std::function<std::string()> read;
  switch (spec.type) {
    case ParameterType::Bool: {
      auto* box = new QCheckBox;
      box->setChecked(std::get<bool>(spec.defaultValue));
      read = [box] { return std::string(box->isChecked() ? "true" : "false"); };
      editor = box;
      break;
    }
    case ParameterType::Int: {
      auto* box = new QSpinBox;
      box->setRange(int(std::max(spec.minimum, -2e9)), int(std::min(spec.maximum, 2e9)));
      box->setValue(int(std::get<std::int64_t>(spec.defaultValue)));
      read = [box] { return std::to_string(box->value()); };
      editor = box;
      break;
    }
    case ParameterType::Double: {
      auto* box = new QDoubleSpinBox;
      box->setDecimals(4);
      box->setRange(std::max(spec.minimum, -1e9), std::min(spec.maximum, 1e9));
      box->setValue(std::get<double>(spec.defaultValue));
      read = [box] { return formatParameterValue(box->value()); };
      editor = box;
      break;
    }
    case ParameterType::Choice: {
      auto* box = new QComboBox;
      for (const auto& c : spec.choices) box->addItem(QString::fromStdString(c));
      box->setCurrentText(QString::fromStdString(std::get<std::string>(spec.defaultValue)));
      read = [box] { return box->currentText().toStdString(); };
      editor = box;
      break;
    }
    case ParameterType::Text: {
      auto* line = new QLineEdit(QString::fromStdString(std::get<std::string>(spec.defaultValue)));
      read = [line] { return line->text().toStdString(); };
      editor = line;
      break;
    }
  }
  editor->setObjectName(QString::fromStdString("param:" + spec.name));
  editor->setToolTip(QString::fromStdString(spec.help));
  form->addRow(QString::fromStdString(spec.name), editor);
  const std::string name = spec.name, byDefault = formatParameterValue(spec.defaultValue);
  return [read, name, byDefault] {
    const std::string v = read();
    return v == byDefault ? std::string() : name + "=" + v;
  };
}

class ExportProgramDialog : public QDialog {
 public:
  ExportProgramDialog(QWidget* parent, std::filesystem::path project)
      : QDialog(parent), project_(std::move(project)) {
    setObjectName("exportProgramDialog");
    setWindowTitle(tr("Export program"));
    setAttribute(Qt::WA_DeleteOnClose);
    auto* layout = new QVBoxLayout(this);
    auto* top = new QFormLayout;
    layout->addLayout(top);
    postProcessor_ = new QComboBox;
    postProcessor_->setObjectName("postProcessor");
    for (const PluginInfo& p : studioPlugins().postProcessors())
      postProcessor_->addItem(QString::fromStdString(p.name),
                              QString::fromStdString(p.description));
    top->addRow(tr("Post-processor"), postProcessor_);
    robot_ = new QComboBox;
    robot_->setObjectName("robot");
    top->addRow(tr("Robot"), robot_);
    run_ = new QComboBox;
    run_->setObjectName("run");
    top->addRow(tr("Run"), run_);
    auto* folderRow = new QHBoxLayout;
    folder_ = new QLineEdit(QString::fromStdString(project_.parent_path().string()));
    folder_->setObjectName("outputFolder");
    auto* browse = new QPushButton(tr("Browse..."));
    connect(browse, &QPushButton::clicked, this, [this] {
      const QString dir = QFileDialog::getExistingDirectory(this, tr("Folder"), folder_->text());
      if (!dir.isEmpty()) folder_->setText(dir);
    });
    folderRow->addWidget(folder_);
    folderRow->addWidget(browse);
    top->addRow(tr("Folder"), folderRow);
    parametersHost_ = new QWidget;
    layout->addWidget(parametersHost_);
    status_ = new QLabel;
    status_->setObjectName("exportStatus");
    status_->setWordWrap(true);
    status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(status_);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
    auto* exportButton = buttons->addButton(tr("Export"), QDialogButtonBox::AcceptRole);
    exportButton->setObjectName("exportButton");
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::close);
    connect(exportButton, &QPushButton::clicked, this, &ExportProgramDialog::exportProgram);
    layout->addWidget(buttons);
    connect(postProcessor_, &QComboBox::currentTextChanged, this,
            &ExportProgramDialog::rebuildParameters);
    fillFromProject();
    rebuildParameters();
  }

 private:
  void fillFromProject() {
    try {
      storage::OpenOptions ro;
      ro.readOnly = true;
      const auto db = storage::ProjectDatabase::open(project_, ro);
      for (const CellPart& p : db.loadCell().parts)
        if (p.kind == PartKind::Robot) robot_->addItem(QString::fromStdString(p.prefix));
      const auto runs = db.listRuns();
      for (auto it = runs.rbegin(); it != runs.rend(); ++it)
        if (it->status == storage::RunStatus::Solved)
          run_->addItem(tr("run %1 (seed %2, %3 s)")
                            .arg(it->id)
                            .arg(qulonglong(it->seed))
                            .arg(it->duration.value_or(0.0), 0, 'f', 2),
                        qlonglong(it->id));
      if (run_->count() == 0) status_->setText(tr("No solved run yet: solve first."));
    } catch (const std::exception& e) {
      status_->setText(QString::fromStdString(e.what()));
    }
  }

  void rebuildParameters() {
    delete parametersHost_->layout();
    for (QWidget* w : parametersHost_->findChildren<QWidget*>(Qt::FindDirectChildrenOnly)) delete w;
    auto* form = new QFormLayout(parametersHost_);
    assignments_.clear();
    const std::string name = postProcessor_->currentText().toStdString();
    if (name.empty()) return;
    const auto post = studioPlugins().createPostProcessor(name);
    for (const ParameterSpec& spec : post->parameters().specs())
      assignments_.push_back(addParameterEditor(form, spec));
  }

  void exportProgram() {
    session::ProgramExportRequest request;
    request.postProcessor = postProcessor_->currentText().toStdString();
    request.robot = robot_->currentText().toStdString();
    if (run_->currentIndex() >= 0) request.run = run_->currentData().toLongLong();
    request.outputDirectory = folder_->text().toStdString();
    for (const auto& read : assignments_)
      if (std::string a = read(); !a.empty()) request.parameters.push_back(a);
    try {
      auto db = storage::ProjectDatabase::open(project_);
      const auto result = session::exportProgram(db, studioPlugins(), request);
      QStringList files;
      for (const auto& f : result.files) files << QString::fromStdString(f.string());
      status_->setText(tr("Wrote %1 (export %2 of run %3).")
                           .arg(files.join(", "))
                           .arg(result.exportId)
                           .arg(result.run));
    } catch (const std::exception& e) {
      status_->setText(tr("Nothing written: %1").arg(QString::fromStdString(e.what())));
    }
  }

  std::filesystem::path project_;
  QComboBox* postProcessor_ = nullptr;
  QComboBox* robot_ = nullptr;
  QComboBox* run_ = nullptr;
  QLineEdit* folder_ = nullptr;
  QWidget* parametersHost_ = nullptr;
  QLabel* status_ = nullptr;
  std::vector<std::function<std::string()>> assignments_;
};

}  // namespace

void showExportProgramDialog(QWidget* parent, const std::filesystem::path& project) {
  auto* dialog = new ExportProgramDialog(parent, project);
  dialog->show();
}

}  // namespace afford::gui
