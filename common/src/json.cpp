#include "zimp/common/json.hpp"

#include <cmath>
#include <iostream>

#include "zimp/common/error.hpp"

namespace zimp {
namespace {

double finite_number(const nlohmann::json& v, const std::string& field, const JsonFields& f) {
  if (!v.is_number()) f.fail(field, "expected a number, got " + v.dump());
  const double x = v.get<double>();
  if (!std::isfinite(x)) f.fail(field, "must be finite");
  return x;
}

}  // namespace

nlohmann::json parse_json(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source + ": malformed JSON at byte " + std::to_string(e.byte));
  } catch (const nlohmann::json::exception& e) {  // e.g. a number too large for a double
    std::string what = e.what();
    throw InputError(source + ": malformed JSON: " + what.substr(what.find(']') + 2));
  }
}

void print_json(const nlohmann::json& doc) { std::cout << doc.dump(2) << std::endl; }

JsonFields::JsonFields(const nlohmann::json& doc, std::string source) : doc_(doc), source_(std::move(source)) {
  if (!doc_.is_object()) throw InputError(source_ + ": expected a JSON object");
}

void JsonFields::fail(const std::string& field, const std::string& problem) const {
  throw InputError(source_ + ": " + field + ": " + problem);
}

bool JsonFields::has(const std::string& key) const { return doc_.contains(key) && !doc_.at(key).is_null(); }

const nlohmann::json& JsonFields::at(const std::string& key) const {
  if (!has(key)) fail(key, "missing");
  return doc_.at(key);
}

double JsonFields::number(const std::string& key) const { return finite_number(at(key), key, *this); }

double JsonFields::positive(const std::string& key) const {
  const double v = number(key);
  if (!(v > 0)) fail(key, "must be > 0 (got " + at(key).dump() + ")");
  return v;
}

Vec3 JsonFields::to_vec3(const nlohmann::json& v, const std::string& field) const {
  if (!v.is_array() || v.size() != 3) fail(field, "expected 3 numbers, got " + v.dump());
  return {finite_number(v[0], field + "[0]", *this), finite_number(v[1], field + "[1]", *this), finite_number(v[2], field + "[2]", *this)};
}

Vec3 JsonFields::vec3(const std::string& key) const { return to_vec3(at(key), key); }

std::vector<Vec3> JsonFields::vec3_list(const std::string& key, std::size_t count) const {
  const nlohmann::json& v = at(key);
  if (!v.is_array() || v.size() != count) fail(key, "expected " + std::to_string(count) + " points, got " + v.dump());
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(to_vec3(v[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<bool> JsonFields::flags(const std::string& key, std::size_t count) const {
  const nlohmann::json& v = at(key);
  if (!v.is_array() || v.size() != count) fail(key, "expected " + std::to_string(count) + " flags, got " + v.dump());
  std::vector<bool> out;
  for (std::size_t i = 0; i < count; ++i) {
    const auto& e = v[i];
    if (e.is_boolean()) {
      out.push_back(e.get<bool>());
    } else if (e.is_number_integer() && (e.get<int>() == 0 || e.get<int>() == 1)) {
      out.push_back(e.get<int>() == 1);
    } else {
      fail(key + "[" + std::to_string(i) + "]", "expected 0, 1, true or false, got " + e.dump());
    }
  }
  return out;
}

}  // namespace zimp
