// File > Export > Program for a robot: a solved run of the saved project written as one robot's
// controller program by a post-processor plugin (session/program_export.hpp), with an editor
// per declared parameter of the chosen post-processor (no per-post-processor code).
#pragma once

#include <filesystem>

class QWidget;

namespace afford::gui {

/// Opens the dialog (non-modal, deleted on close; object name "exportProgramDialog") for the
/// project file `project`. Its widgets: "postProcessor", "robot", "run" (solved runs, latest
/// first), "outputFolder", one "param:<name>" editor per declared parameter, "exportButton",
/// and "exportStatus" showing what was written or why nothing was.
void showExportProgramDialog(QWidget* parent, const std::filesystem::path& project);

}  // namespace afford::gui
