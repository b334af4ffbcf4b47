// The checks a loaded cell passes before any command uses it: the values an import refuses
// (non-finite numbers, rotations that are not rotations, crossed bounds, negative clearances,
// polygon indices outside their points), and models that would read meshes from the file
// system because their mesh bytes are not embedded. Private to afford::storage.
#pragma once

#include "afford/cell/cell.hpp"

namespace afford::storage::detail {

/// Throws std::invalid_argument naming the part, annotation or joint and the bad value.
void validateStoredCell(const CellDescription& cell);

}  // namespace afford::storage::detail
