# Random shortcut inside runs of one transition and one leaf (docs/post-processing.md).
afford_add_plugin(afford-shortcut shortcut.cpp)
