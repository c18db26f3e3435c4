#pragma once
// JSON in and out: parsing that names the source, the --json contract's one document on stdout,
// and typed reads that name the file and the field in every error.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "zimp/core/types.hpp"

namespace zimp {

// Parses JSON text; InputError "SOURCE: malformed JSON at byte N" otherwise.
nlohmann::json parse_json(const std::string& text, const std::string& source);

// Prints a JSON document on stdout (the --json contract: one document, nothing else on stdout).
void print_json(const nlohmann::json& doc);

class JsonFields {
 public:
  JsonFields(const nlohmann::json& doc, std::string source);

  bool has(const std::string& key) const;
  double number(const std::string& key) const;    // finite
  double positive(const std::string& key) const;  // finite and > 0
  Vec3 vec3(const std::string& key) const;
  std::vector<Vec3> vec3_list(const std::string& key, std::size_t count) const;
  std::vector<bool> flags(const std::string& key, std::size_t count) const;  // 0/1 or true/false

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const;

 private:
  const nlohmann::json& at(const std::string& key) const;
  Vec3 to_vec3(const nlohmann::json& v, const std::string& field) const;
  const nlohmann::json& doc_;
  std::string source_;
};

}  // namespace zimp
