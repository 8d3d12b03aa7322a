# Tests of the motion file formats (C3D, TRC, ...).
