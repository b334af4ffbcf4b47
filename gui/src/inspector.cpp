#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QSplitter>
#include <QStyle>
#include <QTimer>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "afford/editor/commands.hpp"
#include "afford/editor/geometry.hpp"
#include "afford/model/kinematics.hpp"
#include "afford/planning/problem_builder.hpp"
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
  scroll_ = new QScrollArea(this);
  scroll_->setWidgetResizable(true);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(scroll_);
  rebuild();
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
  for (const auto& update : updaters_) try {
      update();
    } catch (const std::invalid_argument&) {
      // The annotation is gone (undone); the scene tree clears the selection next.
    }
}

bool Inspector::applyEdit(editor::CommandPtr command) {
  try {
    document_->execute(std::move(command));
    return true;
  } catch (const std::exception& e) {
    refreshValues();
    if (onError) onError(e);
    return false;
  }
}

void Inspector::select(const Selection& selection) {
  if (onSelect) onSelect(selection);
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
  if (set) {
    connect(box, &QDoubleSpinBox::valueChanged, this, [set](double v) { set(v); });
    connect(box, &QDoubleSpinBox::editingFinished, this, [this] { closeMerge(); });
    updaters_.push_back([box, get] {
      const QSignalBlocker block(box);
      box->setValue(get());
    });
  }
  form_->addRow(label, box);
  return box;
}

QPushButton* Inspector::addButton(const QString& key, const QString& text,
                                  const std::function<void()>& onClick) {
  auto* button = new QPushButton(text);
  button->setObjectName(key);
  connect(button, &QPushButton::clicked, this, [onClick] { onClick(); });
  form_->addRow(button);
  return button;
}

QComboBox* Inspector::addChoice(const QString& key, const QString& label,
                                const std::vector<std::string>& items) {
  auto* combo = new QComboBox;
  combo->setObjectName(key);
  for (const std::string& item : items) combo->addItem(QString::fromStdString(item));
  form_->addRow(label, combo);
  return combo;
}

void Inspector::addNameField(const QString& key, const std::string& name,
                             const std::function<void(const std::string&)>& rename) {
  auto* edit = new QLineEdit(QString::fromStdString(name));
  edit->setObjectName(key);
  // Once renamed, the field is stale (focus loss while it is being replaced must not rename
  // again).
  auto done = std::make_shared<bool>(false);
  connect(edit, &QLineEdit::editingFinished, this, [edit, name, rename, done] {
    const std::string text = edit->text().trimmed().toStdString();
    if (*done || text.empty() || text == name) return;
    *done = true;
    rename(text);
  });
  form_->addRow("name", edit);
}

void Inspector::addPoseFields(const QString& key, const std::function<SE3()>& get,
                              const std::function<void(const SE3&)>& set) {
  // As people write poses: x y z in metres, roll pitch yaw (fixed x-y-z axes) in degrees.
  static const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  constexpr double kDegree = M_PI / 180.0;
  for (int k = 0; k < 6; ++k) {
    const bool angle = k >= 3;
    QDoubleSpinBox* box = addNumber(
        key + "." + names[k], QString("%1 %2").arg(key.section('.', -1), names[k]),
        angle ? -180.0 : -100.0, angle ? 180.0 : 100.0, angle ? 2 : 4,
        [get, k, angle] {
          const SE3 pose = get();
          return angle ? rpyOf(pose.R)[k - 3] / kDegree : pose.t[k];
        },
        [get, set, k, angle](double v) {
          const SE3 pose = get();
          Vector3 xyz = pose.t, rpy = rpyOf(pose.R);
          (angle ? rpy[k - 3] : xyz[k]) = angle ? v * kDegree : v;
          set(SE3::fromRpy(xyz, rpy));
        });
    box->setSuffix(angle ? QStringLiteral(" °") : QStringLiteral(" m"));
    if (angle) box->setSingleStep(1.0);
  }
}

void Inspector::addApproachChoice(
    const QString& key,
    const std::function<std::variant<HandleAnnotation, GripperAnnotation>()>& current,
    const std::function<bool(std::variant<HandleAnnotation, GripperAnnotation>)>& put) {
  // A gripper approaches along its frame's x-axis (HPP's convention; y is the closing
  // direction): the choice turns the frame so that x is along an axis of its link, keeping y
  // as near as it can to where it was. The approach axis is drawn in the view (View >
  // Approach axes).
  static const std::pair<const char*, Vector3> axes[6] = {
      {"+x", Vector3::UnitX()},  {"-x", -Vector3::UnitX()}, {"+y", Vector3::UnitY()},
      {"-y", -Vector3::UnitY()}, {"+z", Vector3::UnitZ()},  {"-z", -Vector3::UnitZ()}};
  auto approachOf = [current] {
    return std::get<GripperAnnotation>(current()).position.R.col(0).eval();
  };
  auto* box = new QComboBox;
  box->setObjectName(key + ".approach");
  box->setToolTip(
      tr("The direction the gripper moves in to grasp (its frame's x-axis), along "
         "an axis of its link; drawn as the yellow line through the frame"));
  for (const auto& [name, axis] : axes) box->addItem(tr("link %1").arg(name));
  box->addItem(tr("(other: set roll, pitch, yaw)"));
  auto show = [box, approachOf] {
    const QSignalBlocker block(box);
    const Vector3 x = approachOf();
    int index = 6;
    for (int k = 0; k < 6; ++k)
      if (x.dot(axes[k].second) > 1.0 - 1e-6) index = k;
    box->setCurrentIndex(index);
  };
  show();
  updaters_.push_back(show);
  connect(box, &QComboBox::currentIndexChanged, this, [current, put, show](int index) {
    if (index < 0 || index >= 6) return show();
    GripperAnnotation g = std::get<GripperAnnotation>(current());
    const Vector3 x = axes[index].second;
    Vector3 y = g.position.R.col(1) - g.position.R.col(1).dot(x) * x;
    if (y.norm() < 1e-6) y = g.position.R.col(2) - g.position.R.col(2).dot(x) * x;
    y.normalize();
    g.position.R << x, y, x.cross(y);
    put(g);
  });
  form_->addRow(tr("approach"), box);
}

void Inspector::addFingerFields(const std::string& prefix, const std::string& link,
                                const std::function<GripperAnnotation()>& current,
                                const std::function<bool(GripperAnnotation)>& put) {
  const CellPart* part = findPart(document_->cell(), prefix);
  const Model& model = *document_->model();
  const GripperAnnotation now = current();
  for (std::size_t k = 0; k < now.fingers.size(); ++k) {
    const std::string joint = now.fingers[k].joint;
    const auto index = model.findJoint(prefix + "/" + joint);
    double lower = -10.0, upper = 10.0;
    if (index) {
      const Joint& j = model.joints[*index];
      lower = std::max(lower, model.lowerPositionLimit[j.idxQ]);
      upper = std::min(upper, model.upperPositionLimit[j.idxQ]);
    }
    for (const bool open : {true, false}) {
      auto get = [current, k, open] {
        const GripperAnnotation g = current();
        if (k >= g.fingers.size()) return 0.0;
        return open ? g.fingers[k].open : g.fingers[k].closed;
      };
      QDoubleSpinBox* box =
          addNumber(QString("gripper.finger.%1.%2")
                        .arg(QString::fromStdString(joint), open ? "open" : "closed"),
                    QString::fromStdString(joint) + (open ? tr(" open") : tr(" closed")), lower,
                    upper, 4, get, [current, put, k, open](double v) {
                      GripperAnnotation g = current();
                      if (k >= g.fingers.size()) return;
                      (open ? g.fingers[k].open : g.fingers[k].closed) = v;
                      put(g);
                    });
      box->setToolTip(open ? tr("The finger joint's value while the gripper holds nothing "
                                "(planning keeps it there)")
                           : tr("The value the gripper closes to on a grasp (the exported "
                                "trajectory drives it there while it holds)"));
    }
  }
  // Joints that can be fingers: revolute or prismatic, mimicking none, of this part.
  std::vector<std::string> candidates;
  for (const Joint& j : model.joints)
    if (j.part >= 0 && model.parts[j.part].prefix == prefix && j.nq == 1 &&
        j.type != JointType::Continuous) {
      const std::string local = j.name.substr(prefix.size() + 1);
      if (std::none_of(now.fingers.begin(), now.fingers.end(),
                       [&](const FingerJoint& f) { return f.joint == local; }))
        candidates.push_back(local);
    }
  if (!candidates.empty()) {
    QComboBox* choice = addChoice("gripper.fingerJoint", tr("finger joint"), candidates);
    addButton("addFingerButton", tr("Add this finger joint"), [this, choice, current, put, prefix] {
      const std::string local = choice->currentText().toStdString();
      const Model& m = *document_->model();
      const Joint& j = m.joints[m.jointIndex(prefix + "/" + local)];
      GripperAnnotation g = current();
      // Open at the upper limit, closed at the lower one: the user adjusts both.
      g.fingers.push_back({local, m.upperPositionLimit[j.idxQ], m.lowerPositionLimit[j.idxQ]});
      if (put(g)) QTimer::singleShot(0, this, [this] { rebuild(); });  // rows change
    });
  }
  if (part) {
    const CellPart partCopy = *part;
    addButton("fingersFromSrdfButton", tr("Fingers from the SRDF and URDF"),
              [this, partCopy, link, current, put] {
                try {
                  GripperAnnotation g = current();
                  g.fingers = editor::suggestFingers(partCopy, link);
                  if (put(g)) QTimer::singleShot(0, this, [this] { rebuild(); });
                } catch (const std::exception& e) {
                  if (onError) onError(e);
                }
              });
  }
  if (!now.fingers.empty())
    addButton("clearFingersButton", tr("No finger joints"), [this, current, put] {
      GripperAnnotation g = current();
      g.fingers.clear();
      if (put(g)) QTimer::singleShot(0, this, [this] { rebuild(); });  // rows change
    });
}

void Inspector::addPartFields(const CellPart& part) {
  const Model& model = *document_->model();
  form_->addRow("kind", new QLabel(toString(part.kind)));
  form_->addRow("source", new QLabel(QString::fromStdString(part.source.urdfName)));
  form_->addRow("root joint", new QLabel(toString(part.rootJoint)));
  const std::string prefix = part.prefix;
  if (part.rootJoint == JointType::Fixed) {
    // Robots and environments: where the part stands in the world.
    addPoseFields(
        "base",
        [this, prefix] {
          const CellPart* p = findPart(document_->cell(), prefix);
          return p ? p->basePose : SE3();
        },
        [this, prefix](const SE3& pose) { applyEdit(editor::setBasePose(prefix, pose)); });
  }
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
          auto set = [this, prefix, role](const SE3& pose) {
            applyEdit(editor::setObjectPose(role, prefix, pose));
          };
          addPoseFields(key, get, set);
        }
        if (part.kind == PartKind::Object) addPlaceFields(part, ji);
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

void Inspector::addPlaceFields(const CellPart& object, JointIndex rootJoint) {
  // Supports: the contact surfaces of every other part, by prefixed name.
  std::vector<std::string> supports;
  for (const CellPart& p : document_->cell().parts)
    if (p.prefix != object.prefix)
      for (const ContactAnnotation& c : annotationsOf(p).contacts)
        supports.push_back(p.prefix + "/" + c.name);
  if (supports.empty() || annotationsOf(object).contacts.empty()) return;
  auto* title = new QLabel(tr("<b>Place on a support</b>"));
  form_->addRow(title);
  QComboBox* support = addChoice("placeSupport", "support", supports);
  QComboBox* role = addChoice("placeRole", "as", {"initial", "goal"});
  const Vector& q = document_->initialConfiguration();
  const Joint& j = document_->model()->joints[rootJoint];
  const double x0 = q[j.idxQ], y0 = q[j.idxQ + 1];
  QDoubleSpinBox* x = addNumber(
      "placeX", "x", -100.0, 100.0, 4, [x0] { return x0; }, nullptr);
  QDoubleSpinBox* y = addNumber(
      "placeY", "y", -100.0, 100.0, 4, [y0] { return y0; }, nullptr);
  QDoubleSpinBox* yaw = addNumber(
      "placeYaw", "yaw", -M_PI, M_PI, 4, [] { return 0.0; }, nullptr);
  const std::string prefix = object.prefix;
  addButton("placeButton", tr("Place on the support"), [=, this] {
    editor::PlaceRequest request;
    request.object = prefix;
    request.support = support->currentText().toStdString();
    request.x = x->value();
    request.y = y->value();
    request.yaw = yaw->value();
    request.role = editor::jointRoleFromString(role->currentText().toStdString());
    applyEdit(editor::placeObject(request));
  });
}

void Inspector::addLinkFields(const CellPart& part, const std::string& frame) {
  const Model& m = *document_->model();
  Data data(m);
  forwardKinematics(m, data, document_->initialConfiguration());
  updateFramePlacements(m, data);
  const SE3 pose = data.oMf[m.frameIndex(frame)];
  form_->addRow("world x y z", new QLabel(number(pose.t.x()) + "  " + number(pose.t.y()) + "  " +
                                          number(pose.t.z())));
  const Vector3 rpy = rpyOf(pose.R);
  form_->addRow("roll pitch yaw",
                new QLabel(number(rpy[0]) + "  " + number(rpy[1]) + "  " + number(rpy[2])));
  const std::string prefix = part.prefix;
  const std::string link = frame.substr(prefix.size() + 1);
  const PartAnnotations a = annotationsOf(part);
  auto fresh = [&a](const std::string& base) {
    auto used = [&a](const std::string& n) {
      auto named = [&n](const auto& x) { return x.name == n; };
      return std::any_of(a.grippers.begin(), a.grippers.end(), named) ||
             std::any_of(a.handles.begin(), a.handles.end(), named) ||
             std::any_of(a.contacts.begin(), a.contacts.end(), named);
    };
    std::string n = base;
    for (int k = 2; used(n); ++k) n = base + "_" + std::to_string(k);
    return n;
  };
  const std::string handleName = fresh(link + "_handle"), gripperName = fresh(link + "_gripper");
  addButton("addHandleButton", tr("Add a handle on this link"), [=, this] {
    HandleAnnotation h;
    h.name = handleName;
    h.link = link;
    h.clearance = 0.02;
    if (applyEdit(editor::addHandle(prefix, h)))
      select({Selection::Kind::Handle, prefix, handleName});
  });
  addButton("addGripperButton", tr("Add a gripper on this link"), [=, this] {
    GripperAnnotation g;
    g.name = gripperName;
    g.link = link;
    g.clearance = 0.01;
    try {
      if (part.kind == PartKind::Robot) g.fingers = editor::suggestFingers(part, link);
    } catch (const std::exception& e) {
      if (onError) onError(e);
    }
    if (applyEdit(editor::addGripper(prefix, g)))
      select({Selection::Kind::Gripper, prefix, gripperName});
  });
  auto* suggestions = new QListWidget;
  suggestions->setObjectName("handleSuggestions");
  suggestions->setMinimumHeight(110);
  addButton("suggestHandlesButton", tr("Suggest handles"), [=, this] {
    suggestions->clear();
    proposals_.clear();
    try {
      const CellPart* p = findPart(document_->cell(), prefix);
      if (!p) return;
      proposals_ = editor::suggestHandles(*p, link);
    } catch (const std::exception& e) {
      if (onError) onError(e);
      return;
    }
    for (const editor::HandleProposal& proposal : proposals_)
      suggestions->addItem(
          QString::fromStdString(proposal.handle.name + ": " + proposal.description));
    if (proposals_.empty())
      suggestions->addItem(tr("No handle fits this link's geometry."));
    else
      suggestions->setCurrentRow(0);
    scroll_->ensureWidgetVisible(suggestions);
  });
  form_->addRow(suggestions);
  addButton("acceptSuggestionButton", tr("Add the suggested handle"), [=, this] {
    const int row = suggestions->currentRow();
    if (row < 0 || row >= int(proposals_.size())) return;
    const HandleAnnotation h = proposals_[std::size_t(row)].handle;
    if (applyEdit(editor::addHandle(prefix, h))) select({Selection::Kind::Handle, prefix, h.name});
  });
}

void Inspector::rebuild() {
  updaters_.clear();
  proposals_.clear();
  // The old fields are deleted later: rebuild() may run inside one of their signals (a Remove
  // button whose edit rebuilt the scene tree). Detached now, so that no one finds them.
  if (QWidget* old = scroll_->takeWidget()) {
    old->hide();
    old->setParent(nullptr);
    old->deleteLater();
  }
  body_ = new QWidget;
  form_ = new QFormLayout(body_);
  populate();
  scroll_->setWidget(body_);
}

void Inspector::populate() {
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
      addButton("removePartButton", tr("Remove this model"),
                [this, prefix] { applyEdit(editor::removePart(prefix)); });
      break;
    case Selection::Kind::Link:
      title->setText("<b>" + QString::fromStdString(name) + "</b>");
      addLinkFields(*part, name);
      break;
    case Selection::Kind::Handle:
    case Selection::Kind::Gripper: {
      const bool handle = selection_.kind == Selection::Kind::Handle;
      const QString key = handle ? "handle" : "gripper";
      // Each field reads the annotation back from the document, so undo shows in the form.
      auto current = [this, prefix, name,
                      handle]() -> std::variant<HandleAnnotation, GripperAnnotation> {
        const CellPart* p = findPart(document_->cell(), prefix);
        if (!p) throw std::invalid_argument("model '" + prefix + "' is gone");
        const PartAnnotations a = annotationsOf(*p);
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
          return applyEdit(editor::editHandle(prefix, name, *h));
        return applyEdit(editor::editGripper(prefix, name, std::get<GripperAnnotation>(a)));
      };
      const auto a = current();
      const std::string link =
          handle ? std::get<HandleAnnotation>(a).link : std::get<GripperAnnotation>(a).link;
      addNameField(key + ".name", name,
                   [this, current, put, prefix, kind = selection_.kind](const std::string& to) {
                     auto renamed = current();
                     std::visit([&](auto& x) { x.name = to; }, renamed);
                     if (put(renamed)) select({kind, prefix, to});
                   });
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
      if (!handle) {
        addApproachChoice(key, current, put);
        addFingerFields(
            prefix, link, [current] { return std::get<GripperAnnotation>(current()); },
            [put](GripperAnnotation g) { return put(std::move(g)); });
      }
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
        // Grasp: the initial configuration with a robot's gripper on this handle.
        std::vector<std::string> grippers;
        for (const CellPart& p : document_->cell().parts)
          if (p.prefix != prefix)
            for (const GripperAnnotation& g : annotationsOf(p).grippers)
              grippers.push_back(p.prefix + "/" + g.name);
        if (!grippers.empty()) {
          QComboBox* gripper = addChoice("graspGripper", tr("grasp with"), grippers);
          addButton("graspButton", tr("Start holding it (grasp)"), [=, this] {
            editor::GraspRequest request;
            request.gripper = gripper->currentText().toStdString();
            request.handle = prefix + "/" + name;
            applyEdit(editor::graspHandle(request));
          });
        }
      }
      addButton("removeAnnotationButton",
                handle ? tr("Remove this handle") : tr("Remove this gripper"),
                [this, prefix, name, handle] {
                  applyEdit(handle ? editor::removeHandle(prefix, name)
                                   : editor::removeGripper(prefix, name));
                });
      break;
    }
    case Selection::Kind::Contact: {
      for (const auto& c : annotations.contacts) {
        if (c.name != name) continue;
        addNameField("contact.name", name, [this, prefix, name, c](const std::string& to) {
          ContactAnnotation renamed = c;
          renamed.name = to;
          if (applyEdit(editor::editContact(prefix, name, renamed)))
            select({Selection::Kind::Contact, prefix, to});
        });
        form_->addRow("link", new QLabel(QString::fromStdString(c.link)));
        form_->addRow("points", new QLabel(QString::number(c.points.size())));
        form_->addRow("polygons", new QLabel(QString::number(c.polygons.size())));
        if (!c.polygons.empty() && c.polygons.front().size() >= 3) {
          Vector3 normal;
          const double area = editor::polygonArea(c, &normal);
          auto* areaLabel = new QLabel(number(area));
          areaLabel->setObjectName("contact.area");
          form_->addRow(tr("area (m²)"), areaLabel);
          auto* normalLabel = new QLabel(number(normal.x()) + "  " + number(normal.y()) + "  " +
                                         number(normal.z()));
          normalLabel->setObjectName("contact.normal");
          form_->addRow(tr("normal (link)"), normalLabel);
        }
        addButton("removeAnnotationButton", tr("Remove this contact surface"),
                  [this, prefix, name] { applyEdit(editor::removeContact(prefix, name)); });
      }
      break;
    }
    case Selection::Kind::None:
      break;
  }
}

}  // namespace afford::gui
