# Tests of the skeletal formats (BVH, ASF/AMC) and CSV/JSON motion documents.
