# lab/: the studies and teaching layer (mdplab::lab); mdplab/: the command-line tool.
add_subdirectory(lab)
add_subdirectory(mdplab)
