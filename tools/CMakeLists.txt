add_subdirectory(cellnet)
