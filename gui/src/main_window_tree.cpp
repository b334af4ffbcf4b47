// The studio's main window: the scene tree of the document (parts, links, annotations) and
// the selection it drives, bodies picked in the view, a diagnostic's subjects focused, and the
// edits that start from the tree or a pick (import, contact from a picked face).
#include <QMessageBox>
#include <QStatusBar>
#include <QTreeWidget>
#include <QTreeWidgetItemIterator>
#include <algorithm>

#include "afford/editor/commands.hpp"
#include "afford/editor/geometry.hpp"
#include "afford/gui/main_window.hpp"
#include "afford/gui/viewport.hpp"
#include "panels.hpp"

namespace afford::gui {
namespace {

// The tree item's selection (Selection::Kind, part, name), read back by selectTreeItem.
constexpr int kSelectionRole = Qt::UserRole;

QTreeWidgetItem* addItem(QTreeWidgetItem* parent, const QString& text, Selection::Kind kind,
                         const std::string& part, const std::string& name) {
  auto* item = new QTreeWidgetItem(parent, {text});
  item->setData(0, kSelectionRole, int(kind));
  item->setData(0, kSelectionRole + 1, QString::fromStdString(part));
  item->setData(0, kSelectionRole + 2, QString::fromStdString(name));
  return item;
}

}  // namespace

void MainWindow::rebuildTree() {
  const QSignalBlocker block(tree_);
  // The current item is found again after the rebuild (by kind, part and name).
  QVariantList current;
  if (QTreeWidgetItem* item = tree_->currentItem())
    for (int k = 0; k < 3; ++k) current << item->data(0, kSelectionRole + k);
  tree_->clear();
  if (!document_) return;
  const CellDescription& cell = document_->cell();
  const Model& model = *document_->model();
  const std::pair<PartKind, QString> groups[] = {{PartKind::Robot, tr("Robots")},
                                                 {PartKind::Object, tr("Objects")},
                                                 {PartKind::Environment, tr("Environment")}};
  for (const auto& [kind, title] : groups) {
    auto* group = new QTreeWidgetItem(tree_, {title});
    group->setData(0, kSelectionRole, int(Selection::Kind::None));
    for (const CellPart& part : cell.parts) {
      if (part.kind != kind) continue;
      auto* p = addItem(group, QString::fromStdString(part.prefix), Selection::Kind::Part,
                        part.prefix, part.prefix);
      auto* links = addItem(p, tr("Links"), Selection::Kind::None, part.prefix, "");
      for (const Part& mp : model.parts)
        if (mp.prefix == part.prefix)
          for (FrameIndex f : mp.bodies)
            addItem(links,
                    QString::fromStdString(model.frames[f].name.substr(part.prefix.size() + 1)),
                    Selection::Kind::Link, part.prefix, model.frames[f].name);
      const PartAnnotations a = annotationsOf(part);
      auto section = [&](const QString& name, Selection::Kind k, const auto& list) {
        if (list.empty()) return;
        auto* s = addItem(p, name, Selection::Kind::None, part.prefix, "");
        for (const auto& x : list)
          addItem(s, QString::fromStdString(x.name), k, part.prefix, x.name);
      };
      section(tr("Grippers"), Selection::Kind::Gripper, a.grippers);
      section(tr("Handles"), Selection::Kind::Handle, a.handles);
      section(tr("Contact surfaces"), Selection::Kind::Contact, a.contacts);
    }
  }
  tree_->expandToDepth(1);
  if (current.isEmpty()) return;
  for (QTreeWidgetItemIterator it(tree_); *it; ++it) {
    bool same = true;
    for (int k = 0; k < 3; ++k) same = same && (*it)->data(0, kSelectionRole + k) == current[k];
    if (same) {
      tree_->setCurrentItem(*it);
      return;
    }
  }
  inspector_->setSelection(Selection());  // the selected item is gone (removed, renamed)
  updateSelectionGlow();
  updateGizmo();
}

void MainWindow::selectTreeItem(QTreeWidgetItem* item) {
  Selection s;
  if (item) {
    s.kind = Selection::Kind(item->data(0, kSelectionRole).toInt());
    s.part = item->data(0, kSelectionRole + 1).toString().toStdString();
    s.name = item->data(0, kSelectionRole + 2).toString().toStdString();
  }
  inspector_->setSelection(s);
  updateSelectionGlow();
  updateGizmo();
  viewport_->refresh();
}

void MainWindow::importDialog(PartKind kind) {
  if (!document_) {
    QMessageBox::information(this, tr("Import"),
                             tr("Open a project or start from an example first: parts are "
                                "imported into the open project."));
    return;
  }
  ImportDialog dialog(kind, this);
  if (dialog.exec() != QDialog::Accepted) return;
  const ImportRequest request = dialog.request();
  std::string prefix;
  try {
    CellPart part = partFor(request);
    prefix = part.prefix;
    document_->execute(editor::importPart(std::move(part)));
  } catch (const std::exception& e) {
    statusBar()->showMessage(tr("Import refused: %1").arg(QString::fromStdString(e.what())));
    showError(tr("Cannot import"), e);
    return;
  }
  selectItem({Selection::Kind::Part, prefix, prefix});
  viewport_->fitLastView();
  statusBar()->showMessage(tr("Imported %1 '%2' from %3.")
                               .arg(toString(kind), QString::fromStdString(prefix),
                                    QString::fromStdString(request.file.string())));
}

void MainWindow::addContactFromFace(const FacePick& pick) {
  if (!document_) return;
  if (pick.face < 0) {
    statusBar()->showMessage(
        tr("%1/%2: no flat face there (a sphere or the side of a cylinder).")
            .arg(QString::fromStdString(pick.part), QString::fromStdString(pick.link)));
    return;
  }
  const CellPart* part = nullptr;
  for (const CellPart& p : document_->cell().parts)
    if (p.prefix == pick.part) part = &p;
  if (!part) return;
  const PartAnnotations a = annotationsOf(*part);
  std::string name = pick.link + "_face";
  auto used = [&a](const std::string& n) {
    return std::any_of(a.contacts.begin(), a.contacts.end(),
                       [&n](const ContactAnnotation& c) { return c.name == n; });
  };
  for (int k = 2; used(name); ++k) name = pick.link + "_face_" + std::to_string(k);
  try {
    document_->execute(editor::addContact(
        pick.part, editor::contactFromFace(*part, pick.link, pick.geometry, pick.face, name)));
  } catch (const std::exception& e) {
    statusBar()->showMessage(tr("Edit refused: %1").arg(QString::fromStdString(e.what())));
    showError(tr("Cannot make a contact from this face"), e);
    return;
  }
  selectItem({Selection::Kind::Contact, pick.part, name});
  statusBar()->showMessage(tr("Contact %1/%2 added (face %3 of collision geometry %4 of %5).")
                               .arg(QString::fromStdString(pick.part), QString::fromStdString(name))
                               .arg(pick.face)
                               .arg(pick.geometry)
                               .arg(QString::fromStdString(pick.link)));
}

void MainWindow::focusSubjects(const QStringList& subjects) {
  if (!document_) return;
  const Model& model = *document_->model();
  // The first subject the scene tree shows is selected; the bodies of every subject framed.
  std::vector<std::string> bodies;
  std::optional<Selection> chosen;
  for (const QString& text : subjects) {
    const std::string subject = text.toStdString();
    std::optional<Selection> s;
    const auto slash = subject.find('/');
    const std::string prefix = subject.substr(0, slash);
    const CellPart* part = nullptr;
    for (const CellPart& p : document_->cell().parts)
      if (p.prefix == prefix) part = &p;
    if (!part) continue;  // "rule N"
    const int partIndex = [&] {
      for (std::size_t k = 0; k < model.parts.size(); ++k)
        if (model.parts[k].prefix == prefix) return int(k);
      return -1;
    }();
    if (slash == std::string::npos) {
      s = Selection{Selection::Kind::Part, prefix, prefix};
      if (partIndex >= 0)
        for (FrameIndex f : model.parts[std::size_t(partIndex)].bodies)
          bodies.push_back(model.frames[std::size_t(f)].name);
    } else {
      const std::string name = subject.substr(slash + 1);
      const PartAnnotations a = annotationsOf(*part);
      auto bodyOfLink = [&](const std::string& link) { bodies.push_back(prefix + "/" + link); };
      auto annotation = [&](const auto& list, Selection::Kind kind) {
        for (const auto& x : list)
          if (!s && x.name == name) {
            s = Selection{kind, prefix, name};
            bodyOfLink(x.link);
          }
      };
      annotation(a.handles, Selection::Kind::Handle);
      annotation(a.grippers, Selection::Kind::Gripper);
      annotation(a.contacts, Selection::Kind::Contact);
      if (!s && model.findFrame(subject)) {
        s = Selection{Selection::Kind::Link, prefix, subject};
        bodies.push_back(subject);
      }
      if (!s && model.findJoint(subject)) {
        // A joint: its part, whose inspector has the joint's slider; the joint's child body.
        s = Selection{Selection::Kind::Part, prefix, prefix};
        const JointIndex j = *model.findJoint(subject);
        for (const Frame& f : model.frames)
          if (f.type == FrameType::Body && f.parentJoint == j) bodies.push_back(f.name);
      }
    }
    if (s && !chosen) chosen = s;
  }
  if (chosen) selectItem(*chosen);
  viewport_->frameBodies(bodies);
}

void MainWindow::selectItem(const Selection& s) {
  for (QTreeWidgetItemIterator it(tree_); *it; ++it)
    if (Selection::Kind((*it)->data(0, kSelectionRole).toInt()) == s.kind &&
        (*it)->data(0, kSelectionRole + 1).toString().toStdString() == s.part &&
        (*it)->data(0, kSelectionRole + 2).toString().toStdString() == s.name) {
      tree_->setCurrentItem(*it);
      tree_->scrollToItem(*it);
      return;
    }
}

void MainWindow::selectBody(const QString& frameName) {
  for (QTreeWidgetItemIterator it(tree_); *it; ++it)
    if (Selection::Kind((*it)->data(0, kSelectionRole).toInt()) == Selection::Kind::Link &&
        (*it)->data(0, kSelectionRole + 2).toString() == frameName) {
      tree_->setCurrentItem(*it);
      statusBar()->showMessage(tr("Selected %1").arg(frameName));
      return;
    }
}

}  // namespace afford::gui
