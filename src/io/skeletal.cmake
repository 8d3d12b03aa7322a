# Skeletal formats of mopred::io (BVH, ASF/AMC, CSV, JSON motion). Explicit source list.
target_sources(mopred_io PRIVATE)
