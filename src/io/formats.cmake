# Motion file formats of mopred::io (C3D, TRC, BVH, ...). Sources are listed here, explicitly.
target_sources(mopred_io PRIVATE)
