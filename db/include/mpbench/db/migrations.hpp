#pragma once
// Numbered schema migrations. Migration n moves the schema from version n-1 to n; the applied
// version is kept in table schema_version. A migration is never edited once released: a
// change is a new migration appended to the list in migrations.cpp.
#include "mpbench/db/sqlite.hpp"

namespace mpb::db {

// 0 for an empty database.
int schema_version(Connection& c);
// The version this build writes.
int latest_schema_version();
// Applies the pending migrations, each in its own transaction; returns how many ran. Refuses a
// database newer than this build (an older binary must not write a newer schema).
// Then brings the trials table up to the trial record (ensure_trial_schema).
int migrate(Connection& c);
// Up to `version` only (tests of a migration start from the version before it).
int migrate_to(Connection& c, int version);

}  // namespace mpb::db
