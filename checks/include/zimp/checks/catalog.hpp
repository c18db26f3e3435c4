#pragma once
// `zimp catalog DIR`: an SQLite index of the session logs under a folder: what each session was
// (scenario, source, controller, parameters) and its verdict. Incremental: a log whose size and
// modification time are unchanged is not read again.

#include <nlohmann/json.hpp>
#include <string>

namespace zimp::checks {

struct CatalogOptions {
  std::string dir;
  std::string db_path;      // default DIR/catalog.sqlite
  std::string config_dir;   // robot and arm configs for logs that carry none
  bool check = true;        // run `zimp check` on logs without a verdict.json beside them
};

struct CatalogUpdate {
  int logs = 0;       // found under DIR
  int indexed = 0;    // (re)read this time
  int unchanged = 0;
  int unreadable = 0; // listed with their error
  std::string db_path;
};

// Throws InputError for an unreadable folder or database.
CatalogUpdate update_catalog(const CatalogOptions& options);

// Runs one SQL statement on the catalog and returns its rows as JSON objects (columns in order).
// Throws InputError naming the database and SQLite's message for bad SQL.
nlohmann::ordered_json query_catalog(const std::string& db_path, const std::string& sql);

}  // namespace zimp::checks
