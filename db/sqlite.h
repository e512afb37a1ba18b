#pragma once
// The connection API moved to db/connection.h when PostgreSQL joined SQLite behind it;
// this name stays while code that includes it is switched over.
#include "db/connection.h"
