# Functional data of mopred::core (B-spline basis, endpoint trajectory). Explicit source list.
target_sources(mopred_core PRIVATE)
