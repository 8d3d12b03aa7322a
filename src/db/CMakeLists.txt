# mopred::db: the SQLite motion database (schema, migrations, import/export).
