#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QScrollArea>
#include <QSlider>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <cmath>

#include "afford/editor/commands.hpp"
#include "afford/model/kinematics.hpp"
#include "panels.hpp"

namespace afford::gui {
namespace {

Vector3 rpyOf(const Matrix3& R) {
  return Vector3(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
                 std::atan2(R(1, 0), R(0, 0)));
}

QString number(double v) {
  return QString::number(v, 'g', 6);
}

const CellPart* findPart(const CellDescription& cell, const std::string& prefix) {
  for (const CellPart& p : cell.parts)
    if (p.prefix == prefix) return &p;
  return nullptr;
}

// Slider range of a joint without limits: a turn for rotations, a metre for translations.
std::pair<double, double> sliderRange(const Model& m, const Joint& j) {
  double lo = m.lowerPositionLimit[j.idxQ], hi = m.upperPositionLimit[j.idxQ];
  const bool angular = j.type == JointType::Revolute || j.type == JointType::Continuous;
  if (j.type == JointType::Continuous || !std::isfinite(lo)) lo = angular ? -M_PI : -1.0;
  if (j.type == JointType::Continuous || !std::isfinite(hi)) hi = angular ? M_PI : 1.0;
  return {lo, hi};
}

}  // namespace

Inspector::Inspector(QWidget* parent) : QWidget(parent) {
  auto* scroll = new QScrollArea(this);
  scroll->setWidgetResizable(true);
  body_ = new QWidget;
  form_ = new QFormLayout(body_);
  scroll->setWidget(body_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(scroll);
}

void Inspector::setDocument(StudioDocument* document) {
  document_ = document;
  selection_ = {};
  rebuild();
}

void Inspector::setSelection(const Selection& selection) {
  selection_ = selection;
  rebuild();
}

void Inspector::refreshValues() {
  for (const auto& update : updaters_) update();
}

void Inspector::applyEdit(editor::CommandPtr command) {
  try {
    document_->execute(std::move(command));
  } catch (const std::exception& e) {
    refreshValues();
    if (onError) onError(e);
  }
}

QDoubleSpinBox* Inspector::addNumber(const QString& key, const QString& label, double minimum,
                                     double maximum, int decimals,
                                     const std::function<double()>& get,
                                     const std::function<void(double)>& set) {
  auto* box = new QDoubleSpinBox;
  box->setObjectName(key);
  box->setRange(minimum, maximum);
  box->setDecimals(decimals);
  box->setSingleStep(decimals >= 3 ? 0.01 : 0.1);
  box->setKeyboardTracking(false);  // one edit per value entered, not per digit typed
  box->setValue(get());
  connect(box, &QDoubleSpinBox::valueChanged, this, [set](double v) { set(v); });
  connect(box, &QDoubleSpinBox::editingFinished, this, [this] { closeMerge(); });
  updaters_.push_back([box, get] {
    const QSignalBlocker block(box);
    box->setValue(get());
  });
  form_->addRow(label, box);
  return box;
}

void Inspector::addPoseFields(const QString& key, const std::function<SE3()>& get,
                              const std::function<void(const SE3&)>& set) {
  static const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int k = 0; k < 6; ++k) {
    const bool angle = k >= 3;
    addNumber(
        key + "." + names[k], QString("%1 %2").arg(key.section('.', -1), names[k]),
        angle ? -M_PI : -100.0, angle ? M_PI : 100.0, 4,
        [get, k, angle] {
          const SE3 pose = get();
          return angle ? rpyOf(pose.R)[k - 3] : pose.t[k];
        },
        [get, set, k, angle](double v) {
          const SE3 pose = get();
          Vector3 xyz = pose.t, rpy = rpyOf(pose.R);
          (angle ? rpy[k - 3] : xyz[k]) = v;
          set(SE3::fromRpy(xyz, rpy));
        });
  }
}

void Inspector::addPartFields(const CellPart& part) {
  const Model& model = *document_->model();
  form_->addRow("kind", new QLabel(toString(part.kind)));
  form_->addRow("source", new QLabel(QString::fromStdString(part.source.urdfName)));
  form_->addRow("root joint", new QLabel(toString(part.rootJoint)));
  for (const Part& p : model.parts) {
    if (p.prefix != part.prefix) continue;
    for (JointIndex ji : p.joints) {
      const Joint& j = model.joints[ji];
      if (j.nq == 0) continue;
      const std::string name = j.name;
      if (j.type == JointType::Floating) {
        // Object poses: the initial pose and the goal pose, as x y z roll pitch yaw.
        for (const auto role : {editor::JointRole::Initial, editor::JointRole::Goal}) {
          const bool initial = role == editor::JointRole::Initial;
          const QString key = QString::fromStdString(name) + (initial ? ".initial" : ".goal");
          auto get = [this, ji, initial] {
            const Vector q =
                initial ? document_->initialConfiguration() : document_->goalConfiguration();
            const Joint& jj = document_->model()->joints[ji];
            const Eigen::Quaterniond quat(q[jj.idxQ + 6], q[jj.idxQ + 3], q[jj.idxQ + 4],
                                          q[jj.idxQ + 5]);
            return SE3(quat, Vector3(q[jj.idxQ], q[jj.idxQ + 1], q[jj.idxQ + 2]));
          };
          const std::string prefix = part.prefix;
          auto set = [this, prefix, role](const SE3& pose) {
            applyEdit(editor::setObjectPose(role, prefix, pose));
          };
          addPoseFields(key, get, set);
        }
        continue;
      }
      if (j.type == JointType::Planar) continue;  // no built-in example has one
      // A slider and a number for a one-value joint of the initial configuration.
      const auto [lo, hi] = sliderRange(model, j);
      auto get = [this, ji] {
        return jointValues(*document_->model(), document_->initialConfiguration(), ji).front();
      };
      auto set = [this, name](double v) {
        applyEdit(editor::setJointValues(editor::JointRole::Initial, name, {v}));
      };
      auto* row = new QWidget;
      auto* h = new QHBoxLayout(row);
      h->setContentsMargins(0, 0, 0, 0);
      auto* slider = new QSlider(Qt::Horizontal);
      slider->setObjectName(QString::fromStdString("joint:" + name));
      slider->setRange(0, 1000);
      auto* box = new QDoubleSpinBox;
      box->setObjectName(QString::fromStdString("jointValue:" + name));
      box->setRange(lo, hi);
      box->setDecimals(4);
      box->setSingleStep((hi - lo) / 100.0);
      box->setKeyboardTracking(false);
      h->addWidget(slider, 1);
      h->addWidget(box);
      const double low = lo, high = hi;
      auto show = [slider, box, get, low, high] {
        const QSignalBlocker b1(slider), b2(box);
        const double v = get();
        box->setValue(v);
        slider->setValue(int(std::lround(1000.0 * (v - low) / (high - low))));
      };
      show();
      updaters_.push_back(show);
      connect(slider, &QSlider::valueChanged, this,
              [set, low, high](int s) { set(low + (high - low) * s / 1000.0); });
      connect(box, &QDoubleSpinBox::valueChanged, this, [set](double v) { set(v); });
      // A drag or a typed value is one undo step: the merge closes when it ends.
      connect(slider, &QSlider::sliderReleased, this, [this] { closeMerge(); });
      connect(box, &QDoubleSpinBox::editingFinished, this, [this] { closeMerge(); });
      form_->addRow(QString::fromStdString(name.substr(part.prefix.size() + 1)), row);
    }
  }
}

void Inspector::rebuild() {
  updaters_.clear();
  while (form_->rowCount() > 0) form_->removeRow(0);
  if (!document_ || selection_.kind == Selection::Kind::None) {
    form_->addRow(
        new QLabel(tr("Select a model, link or annotation in the scene tree or the "
                      "3D view.")));
    return;
  }
  const CellPart* part = findPart(document_->cell(), selection_.part);
  if (!part) return;
  const std::string& name = selection_.name;
  auto* title = new QLabel("<b>" + QString::fromStdString(selection_.part + "/" + name) + "</b>");
  title->setObjectName("inspectorTitle");
  form_->addRow(title);
  const PartAnnotations annotations = annotationsOf(*part);
  const std::string prefix = part->prefix;
  switch (selection_.kind) {
    case Selection::Kind::Part:
      title->setText("<b>" + QString::fromStdString(prefix) + "</b>");
      addPartFields(*part);
      break;
    case Selection::Kind::Link: {
      const Model& m = *document_->model();
      Data data(m);
      forwardKinematics(m, data, document_->initialConfiguration());
      updateFramePlacements(m, data);
      const SE3 pose = data.oMf[m.frameIndex(name)];
      title->setText("<b>" + QString::fromStdString(name) + "</b>");
      form_->addRow("world x y z", new QLabel(number(pose.t.x()) + "  " + number(pose.t.y()) +
                                              "  " + number(pose.t.z())));
      const Vector3 rpy = rpyOf(pose.R);
      form_->addRow("roll pitch yaw",
                    new QLabel(number(rpy[0]) + "  " + number(rpy[1]) + "  " + number(rpy[2])));
      break;
    }
    case Selection::Kind::Handle:
    case Selection::Kind::Gripper: {
      const bool handle = selection_.kind == Selection::Kind::Handle;
      const QString key = handle ? "handle" : "gripper";
      // Each field reads the annotation back from the document, so undo shows in the form.
      auto current = [this, prefix, name,
                      handle]() -> std::variant<HandleAnnotation, GripperAnnotation> {
        const PartAnnotations a = annotationsOf(*findPart(document_->cell(), prefix));
        if (handle) {
          for (const auto& h : a.handles)
            if (h.name == name) return h;
        } else {
          for (const auto& g : a.grippers)
            if (g.name == name) return g;
        }
        throw std::invalid_argument("annotation '" + name + "' is gone");
      };
      auto put = [this, prefix, name](std::variant<HandleAnnotation, GripperAnnotation> a) {
        if (auto* h = std::get_if<HandleAnnotation>(&a))
          applyEdit(editor::editHandle(prefix, name, *h));
        else
          applyEdit(editor::editGripper(prefix, name, std::get<GripperAnnotation>(a)));
      };
      const auto a = current();
      const std::string link =
          handle ? std::get<HandleAnnotation>(a).link : std::get<GripperAnnotation>(a).link;
      form_->addRow("link", new QLabel(QString::fromStdString(link)));
      auto pose = [current] {
        const auto a = current();
        return std::visit([](const auto& x) { return x.position; }, a);
      };
      addPoseFields(key, pose, [current, put](const SE3& p) {
        auto a = current();
        std::visit([&](auto& x) { x.position = p; }, a);
        put(a);
      });
      addNumber(
          key + ".clearance", "clearance", 0.0, 1.0, 4,
          [current] { return std::visit([](const auto& x) { return x.clearance; }, current()); },
          [current, put](double v) {
            auto a = current();
            std::visit([&](auto& x) { x.clearance = v; }, a);
            put(a);
          });
      if (handle) {
        static const char* dofs[6] = {"x", "y", "z", "rx", "ry", "rz"};
        auto* row = new QWidget;
        auto* h = new QHBoxLayout(row);
        h->setContentsMargins(0, 0, 0, 0);
        for (int k = 0; k < 6; ++k) {
          auto* box = new QCheckBox(dofs[k]);
          box->setObjectName(QString("handle.mask.%1").arg(dofs[k]));
          auto get = [current, k] { return std::get<HandleAnnotation>(current()).mask[k]; };
          box->setChecked(get());
          updaters_.push_back([box, get] {
            const QSignalBlocker b(box);
            box->setChecked(get());
          });
          connect(box, &QCheckBox::toggled, this, [current, put, k](bool on) {
            auto a = std::get<HandleAnnotation>(current());
            a.mask[k] = on;
            put(a);
          });
          h->addWidget(box);
        }
        form_->addRow("constrained", row);
        const Vector3 d = std::get<HandleAnnotation>(a).approachingDirection;
        form_->addRow("approach",
                      new QLabel(number(d.x()) + "  " + number(d.y()) + "  " + number(d.z())));
      }
      break;
    }
    case Selection::Kind::Contact: {
      for (const auto& c : annotations.contacts)
        if (c.name == name) {
          form_->addRow("link", new QLabel(QString::fromStdString(c.link)));
          form_->addRow("points", new QLabel(QString::number(c.points.size())));
          form_->addRow("polygons", new QLabel(QString::number(c.polygons.size())));
        }
      break;
    }
    case Selection::Kind::None:
      break;
  }
}

TaskPanel::TaskPanel(QWidget* parent) : QWidget(parent) {
  list_ = new QTreeWidget(this);
  list_->setObjectName("taskList");
  list_->setHeaderLabels({tr("joint"), tr("initial"), tr("goal")});
  list_->setRootIsDecorated(false);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(list_);
}

void TaskPanel::setDocument(StudioDocument* document) {
  document_ = document;
  refresh();
}

void TaskPanel::refresh() {
  list_->clear();
  if (!document_) return;
  const CellDescription& cell = document_->cell();
  auto text = [](const std::vector<double>& v) {
    QStringList parts;
    for (double x : v) parts << number(x);
    return parts.join(' ');
  };
  std::map<std::string, std::pair<QString, QString>> rows;
  for (const auto& [joint, values] : cell.initialJointValues) rows[joint].first = text(values);
  for (const auto& [joint, values] : cell.goalJointValues) rows[joint].second = text(values);
  for (const auto& [joint, texts] : rows)
    new QTreeWidgetItem(list_, {QString::fromStdString(joint), texts.first,
                                texts.second.isEmpty() ? tr("free") : texts.second});
  list_->header()->resizeSections(QHeaderView::ResizeToContents);
}

}  // namespace afford::gui
