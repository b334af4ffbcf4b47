// File > Import: a robot, an object or an environment from URDF (+ SRDF), or an object from a
// bare mesh, made by editor/import.hpp and added with editor::importPart.
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "afford/editor/import.hpp"
#include "panels.hpp"

namespace afford::gui {

bool isMeshFile(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  for (const char* mesh : {".stl", ".dae", ".obj", ".ply", ".gltf", ".glb"})
    if (ext == mesh) return true;
  return false;
}

CellPart partFor(const ImportRequest& request) {
  if (request.file.empty()) throw std::invalid_argument("import: no file given");
  const std::string prefix = request.prefix.empty() ? request.file.stem().string() : request.prefix;
  if (isMeshFile(request.file)) {
    if (request.kind != PartKind::Object)
      throw std::invalid_argument("import: '" + request.file.string() +
                                  "' is a mesh; a bare mesh becomes an object, a " +
                                  toString(request.kind) + " needs a URDF");
    return editor::meshObjectPart(prefix, request.file, request.lower, request.upper);
  }
  switch (request.kind) {
    case PartKind::Robot:
      return editor::robotPart(prefix, request.file, request.srdf, request.pose);
    case PartKind::Object:
      return editor::objectPart(prefix, request.file, request.srdf, request.lower, request.upper);
    case PartKind::Environment:
      return editor::environmentPart(prefix, request.file, request.srdf, request.pose);
  }
  throw std::invalid_argument("import: unknown part kind");
}

namespace {

QDoubleSpinBox* number(const QString& name, double value, double range) {
  auto* box = new QDoubleSpinBox;
  box->setObjectName(name);
  box->setRange(-range, range);
  box->setDecimals(3);
  box->setSingleStep(0.05);
  box->setValue(value);
  return box;
}

QWidget* row(std::initializer_list<QWidget*> widgets) {
  auto* w = new QWidget;
  auto* h = new QHBoxLayout(w);
  h->setContentsMargins(0, 0, 0, 0);
  for (QWidget* x : widgets) h->addWidget(x);
  return w;
}

}  // namespace

ImportDialog::ImportDialog(PartKind kind, QWidget* parent) : QDialog(parent), kind_(kind) {
  setObjectName("importDialog");
  setWindowTitle(tr("Import a %1").arg(toString(kind)));
  auto* form = new QFormLayout;
  prefix_ = new QLineEdit;
  prefix_->setObjectName("importPrefix");
  prefix_->setPlaceholderText(tr("the file's name"));
  form->addRow(tr("name (prefix)"), prefix_);
  auto browse = [this](QLineEdit* edit, const QString& filter) {
    auto* button = new QPushButton(tr("Browse..."));
    connect(button, &QPushButton::clicked, this, [this, edit, filter] {
      const QString path =
          QFileDialog::getOpenFileName(this, tr("Choose a file"), edit->text(), filter);
      if (!path.isEmpty()) edit->setText(path);
    });
    return button;
  };
  file_ = new QLineEdit;
  file_->setObjectName("importFile");
  const QString models = kind == PartKind::Object
                             ? tr("URDF or mesh (*.urdf *.stl *.dae *.obj *.ply *.gltf *.glb)")
                             : tr("URDF (*.urdf)");
  form->addRow(kind == PartKind::Object ? tr("URDF or mesh") : tr("URDF"),
               row({file_, browse(file_, models + ";;" + tr("All files (*)"))}));
  srdf_ = new QLineEdit;
  srdf_->setObjectName("importSrdf");
  srdf_->setPlaceholderText(tr("optional: grippers, handles, contacts"));
  form->addRow(tr("SRDF"), row({srdf_, browse(srdf_, tr("SRDF (*.srdf);;All files (*)"))}));
  if (kind == PartKind::Object) {
    // Where the object may be sampled (its root translation bounds).
    lower_ = {number("importLowerX", -2, 100), number("importLowerY", -2, 100),
              number("importLowerZ", 0, 100)};
    upper_ = {number("importUpperX", 2, 100), number("importUpperY", 2, 100),
              number("importUpperZ", 2, 100)};
    form->addRow(tr("lower x y z"), row({lower_[0], lower_[1], lower_[2]}));
    form->addRow(tr("upper x y z"), row({upper_[0], upper_[1], upper_[2]}));
  } else {
    pose_ = {number("importX", 0, 100), number("importY", 0, 100), number("importZ", 0, 100),
             number("importYaw", 0, M_PI)};
    form->addRow(tr("base x y z"), row({pose_[0], pose_[1], pose_[2]}));
    form->addRow(tr("base yaw"), pose_[3]);
  }
  auto* note =
      new QLabel(tr("Meshes are copied into the project. package:// paths are resolved through "
                    "ROS_PACKAGE_PATH."));
  note->setWordWrap(true);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(note);
  layout->addWidget(buttons);
}

ImportRequest ImportDialog::request() const {
  ImportRequest r;
  r.kind = kind_;
  r.prefix = prefix_->text().trimmed().toStdString();
  r.file = file_->text().trimmed().toStdString();
  r.srdf = srdf_->text().trimmed().toStdString();
  if (kind_ == PartKind::Object) {
    r.lower = Vector3(lower_[0]->value(), lower_[1]->value(), lower_[2]->value());
    r.upper = Vector3(upper_[0]->value(), upper_[1]->value(), upper_[2]->value());
  } else {
    r.pose = SE3::fromRpy(Vector3(pose_[0]->value(), pose_[1]->value(), pose_[2]->value()),
                          Vector3(0, 0, pose_[3]->value()));
  }
  return r;
}

}  // namespace afford::gui
