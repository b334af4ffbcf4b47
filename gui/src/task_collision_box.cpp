// The Task panel's collision section: the task's security margins (by pair type, by part, link or
// pair of them), the pairs it disables and the preplacement distances, listed and edited; every
// change is an editor command (set-type-margin, set-margin, disable-collision,
// set-preplacement and their removals).
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTreeWidget>
#include <QVBoxLayout>

#include "afford/editor/commands.hpp"
#include "panels.hpp"

namespace afford::gui {
namespace {

QString number(double v) {
  return QString::number(v, 'g', 6);
}

QString text(const std::string& s) {
  return QString::fromStdString(s);
}

// What a row of the list states, kept in its item: the kind and the names that identify it.
enum class Row { PairType, Margin, Disabled, Preplacement };

}  // namespace

TaskCollisionBox::TaskCollisionBox(QWidget* parent) : QWidget(parent) {
  list_ = new QTreeWidget;
  list_->setObjectName("collisionList");
  list_->setHeaderLabels({tr("statement"), tr("value")});
  list_->setRootIsDecorated(false);
  kind_ = new QComboBox;
  kind_->setObjectName("collisionKind");
  for (PairType t : kPairTypes)
    kind_->addItem(tr("margin of %1 pairs").arg(toString(t)), QString("type:") + toString(t));
  kind_->addItem(tr("margin of a part or link, or of two"), QString("margin"));
  kind_->addItem(tr("never check two links"), QString("disable"));
  kind_->addItem(tr("preplacement distance of an object [contact]"), QString("preplacement"));
  names_ = new QLineEdit;
  names_->setObjectName("collisionNames");
  names_->setPlaceholderText(tr("names, space-separated (box, arm/hand_link, box/bottom)"));
  value_ = new QDoubleSpinBox;
  value_->setObjectName("collisionValue");
  value_->setDecimals(4);
  value_->setRange(0.0, 10.0);
  value_->setSingleStep(0.005);
  value_->setSuffix(" m");
  auto* set = new QPushButton(tr("Set"));
  set->setObjectName("collisionSetButton");
  auto* remove = new QPushButton(tr("Remove selected"));
  remove->setObjectName("collisionRemoveButton");
  connect(set, &QPushButton::clicked, this, [this] { run([this] { return setCommand(); }); });
  connect(remove, &QPushButton::clicked, this, [this] { run([this] { return removeCommand(); }); });
  auto* row = new QWidget;
  auto* h = new QHBoxLayout(row);
  h->setContentsMargins(0, 0, 0, 0);
  h->addWidget(kind_);
  h->addWidget(names_, 1);
  h->addWidget(value_);
  h->addWidget(set);
  h->addWidget(remove);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(new QLabel(tr("Collision margins, disabled pairs, preplacement")));
  layout->addWidget(list_, 1);
  layout->addWidget(row);
}

void TaskCollisionBox::setDocument(StudioDocument* document) {
  document_ = document;
  refresh();
}

void TaskCollisionBox::refresh() {
  list_->clear();
  if (!document_) return;
  const TaskModel& task = document_->cell().task;
  const auto add = [&](Row kind, const QString& statement, const QString& value,
                       const QStringList& key) {
    auto* item = new QTreeWidgetItem(list_, {statement, value});
    item->setData(0, Qt::UserRole, int(kind));
    item->setData(0, Qt::UserRole + 1, key);
  };
  for (PairType t : kPairTypes)
    add(Row::PairType, tr("%1 pairs").arg(toString(t)), number(task.pairTypeMargins.of(t)) + " m",
        {QString(toString(t))});
  for (const MarginOverride& m : task.marginOverrides)
    add(Row::Margin,
        m.second.empty() ? tr("pairs of %1").arg(text(m.first))
                         : tr("%1 / %2").arg(text(m.first), text(m.second)),
        number(m.margin) + " m", {text(m.first), text(m.second)});
  for (const DisabledPair& d : task.disabledPairs)
    add(Row::Disabled, tr("%1 / %2").arg(text(d.link1), text(d.link2)), tr("never checked"),
        {text(d.link1), text(d.link2)});
  for (const PreplacementDistance& p : task.preplacementDistances)
    add(Row::Preplacement,
        tr("preplacement of %1").arg(text(p.contact.empty() ? p.object : p.contact)),
        number(p.distance) + " m", {text(p.object), text(p.contact)});
  list_->header()->resizeSections(QHeaderView::ResizeToContents);
}

void TaskCollisionBox::run(const std::function<editor::CommandPtr()>& make) {
  if (!document_) return;
  try {
    document_->execute(make());
  } catch (const std::exception& e) {
    if (onError) onError(e);
  }
}

editor::CommandPtr TaskCollisionBox::setCommand() const {
  const QString kind = kind_->currentData().toString();
  std::vector<std::string> names;
  for (const QString& n : names_->text().split(' ', Qt::SkipEmptyParts))
    names.push_back(n.toStdString());
  const double v = value_->value();
  if (kind.startsWith("type:"))
    return editor::setPairTypeMargin(pairTypeFromString(kind.mid(5).toStdString()), v);
  if (kind == "margin") {
    if (names.empty() || names.size() > 2)
      throw std::invalid_argument("a margin names one or two parts or links");
    return editor::setMarginOverride({names[0], names.size() > 1 ? names[1] : "", v});
  }
  if (kind == "disable") {
    if (names.size() != 2) throw std::invalid_argument("name the two links of the pair");
    return editor::disableCollisionPair({names[0], names[1]});
  }
  if (names.empty() || names.size() > 2)
    throw std::invalid_argument("name the object, and optionally one of its contacts");
  return editor::setPreplacementDistance({names[0], names.size() > 1 ? names[1] : "", v});
}

editor::CommandPtr TaskCollisionBox::removeCommand() const {
  const QTreeWidgetItem* item = list_->currentItem();
  if (!item) throw std::invalid_argument("select a statement to remove");
  const auto kind = Row(item->data(0, Qt::UserRole).toInt());
  const QStringList key = item->data(0, Qt::UserRole + 1).toStringList();
  switch (kind) {
    case Row::PairType:  // a pair type always has a margin: removing it sets 0
      return editor::setPairTypeMargin(pairTypeFromString(key[0].toStdString()), 0.0);
    case Row::Margin:
      return editor::removeMarginOverride(key[0].toStdString(), key[1].toStdString());
    case Row::Disabled:
      return editor::enableCollisionPair({key[0].toStdString(), key[1].toStdString()});
    case Row::Preplacement:
      return editor::removePreplacementDistance(key[0].toStdString(), key[1].toStdString());
  }
  throw std::invalid_argument("unknown statement");
}

}  // namespace afford::gui
