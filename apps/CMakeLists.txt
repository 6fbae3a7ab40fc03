# lab/: the studies and teaching layer (mdplab::lab); mdplab/: the command-line tool.
add_subdirectory(lab)
add_subdirectory(mdplab)
# python/: the Python module (MDPLAB_PYTHON=AUTO|ON|OFF).
add_subdirectory(python)
