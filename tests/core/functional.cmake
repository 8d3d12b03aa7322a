# Tests of the functional data headers.
