# Tests of mopred::db.
