# Random shortcut inside runs of one transition and one leaf, after the removal of detours that
# return to a grasp state's leaf (docs/post-processing.md).
afford_add_plugin(afford-shortcut shortcut.cpp direct_piece.cpp revisits.cpp)
