#include "zimp/recorder/lcm_schema.hpp"

#include <cctype>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "zimp/recorder/log_format.hpp"

namespace zimp::recorder {

// Generated at configure time from lcmtypes/*.lcm (recorder/CMakeLists.txt).
std::vector<std::pair<std::string, std::string>> embedded_lcm_files();

namespace {

// Tokens of a .lcm file: identifiers/numbers and single punctuation, comments removed.
struct Token {
  std::string text;
  int line;
};

std::vector<Token> tokenize(const std::string& src) {
  std::vector<Token> out;
  int line = 1;
  for (std::size_t i = 0; i < src.size();) {
    const char c = src[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (src.compare(i, 2, "//") == 0) {
      while (i < src.size() && src[i] != '\n') ++i;
    } else if (src.compare(i, 2, "/*") == 0) {
      const std::size_t end = src.find("*/", i + 2);
      for (std::size_t k = i; k < std::min(end, src.size()); ++k) line += src[k] == '\n';
      i = end == std::string::npos ? src.size() : end + 2;
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-') {
      std::size_t j = i;
      while (j < src.size() && (std::isalnum(static_cast<unsigned char>(src[j])) || src[j] == '_' || src[j] == '.' || src[j] == '-')) ++j;
      out.push_back({src.substr(i, j - i), line});
      i = j;
    } else {
      out.push_back({std::string(1, c), line});
      ++i;
    }
  }
  return out;
}

const std::map<std::string, int>& primitive_sizes() {
  static const std::map<std::string, int> sizes = {{"int8_t", 1}, {"byte", 1}, {"boolean", 1}, {"int16_t", 2},
                                                    {"int32_t", 4}, {"float", 4}, {"int64_t", 8}, {"double", 8},
                                                    {"string", -1}};
  return sizes;
}

class Cursor {
 public:
  Cursor(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  const std::uint8_t* take(std::size_t k) {
    if (n_ - at_ < k) throw std::runtime_error("message shorter than its schema");
    const std::uint8_t* r = p_ + at_;
    at_ += k;
    return r;
  }
  std::size_t remaining() const { return n_ - at_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t at_ = 0;
};

std::string format_double(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Reads one primitive; its value as text (and as an integer for array sizes).
std::string read_primitive(const std::string& type, Cursor& c, std::int64_t* as_int) {
  std::int64_t v = 0;
  if (type == "int8_t" || type == "boolean") {
    v = static_cast<std::int8_t>(*c.take(1));
  } else if (type == "byte") {
    v = *c.take(1);
  } else if (type == "int16_t") {
    const std::uint8_t* p = c.take(2);
    v = static_cast<std::int16_t>((p[0] << 8) | p[1]);
  } else if (type == "int32_t") {
    v = static_cast<std::int32_t>(load_be32(c.take(4)));
  } else if (type == "int64_t") {
    v = static_cast<std::int64_t>(load_be64(c.take(8)));
  } else if (type == "float") {
    const std::uint32_t bits = load_be32(c.take(4));
    float f;
    std::memcpy(&f, &bits, 4);
    return format_double(f);
  } else if (type == "double") {
    const std::uint64_t bits = load_be64(c.take(8));
    double d;
    std::memcpy(&d, &bits, 8);
    return format_double(d);
  } else if (type == "string") {
    const std::uint32_t len = load_be32(c.take(4));  // includes the terminating NUL
    const std::uint8_t* p = c.take(len);
    return std::string(reinterpret_cast<const char*>(p), len > 0 ? len - 1 : 0);
  }
  if (as_int) *as_int = v;
  return std::to_string(v);
}

}  // namespace

SchemaSet::SchemaSet(const std::vector<std::pair<std::string, std::string>>& files) {
  for (const auto& [file, text] : files) {
    const std::vector<Token> t = tokenize(text);
    std::size_t i = 0;
    auto fail = [&](const std::string& what) {
      const int line = i < t.size() ? t[i].line : (t.empty() ? 0 : t.back().line);
      throw std::runtime_error(file + ": line " + std::to_string(line) + ": " + what);
    };
    auto expect = [&](const char* s) {
      if (i >= t.size() || t[i].text != s) fail(std::string("expected '") + s + "'");
      ++i;
    };
    while (i < t.size()) {
      if (t[i].text == "package") {
        i += 2;
        expect(";");
      } else if (t[i].text == "struct") {
        ++i;
        if (i >= t.size()) fail("struct name missing");
        SchemaStruct s{t[i++].text, {}};
        expect("{");
        while (i < t.size() && t[i].text != "}") {
          if (t[i].text == "const") {  // constants carry no bytes
            while (i < t.size() && t[i].text != ";") ++i;
            expect(";");
            continue;
          }
          if (i + 1 >= t.size()) fail("member truncated");
          SchemaMember m;
          m.type = t[i++].text;
          if (const auto dot = m.type.rfind('.'); dot != std::string::npos) m.type = m.type.substr(dot + 1);
          m.name = t[i++].text;
          while (i < t.size() && t[i].text == "[") {
            ++i;
            if (i >= t.size()) fail("array size missing");
            m.dims.push_back(t[i++].text);
            expect("]");
          }
          expect(";");
          s.members.push_back(std::move(m));
        }
        expect("}");
        structs_[s.name] = std::move(s);
      } else {
        fail("unexpected '" + t[i].text + "'");
      }
    }
  }
}

const SchemaStruct* SchemaSet::find(const std::string& name) const {
  const auto it = structs_.find(name);
  return it == structs_.end() ? nullptr : &it->second;
}

std::vector<std::pair<std::string, std::string>> SchemaSet::decode(const std::string& name, const std::uint8_t* data,
                                                                   std::size_t size) const {
  std::vector<std::pair<std::string, std::string>> out;
  Cursor c(data, size);
  c.take(8);  // the type hash; nested structs carry none
  // Recursive descent over the schema, naming each value by its path.
  auto decode_struct = [&](auto&& self, const SchemaStruct& s, const std::string& prefix) -> void {
    std::map<std::string, std::int64_t> ints;  // members that array sizes may refer to
    for (const SchemaMember& m : s.members) {
      std::vector<std::int64_t> dims;
      for (const std::string& d : m.dims) {
        if (std::isdigit(static_cast<unsigned char>(d[0]))) {
          dims.push_back(std::stoll(d));
        } else {
          const auto it = ints.find(d);
          if (it == ints.end() || it->second < 0) throw std::runtime_error(s.name + "." + m.name + ": bad array size " + d);
          dims.push_back(it->second);
        }
      }
      const SchemaStruct* nested = primitive_sizes().count(m.type) ? nullptr : find(m.type);
      if (!nested && !primitive_sizes().count(m.type)) throw std::runtime_error(s.name + "." + m.name + ": unknown type " + m.type);
      if (m.type == "byte" && dims.size() == 1) {  // a blob (an octree): one hex column, not thousands
        static constexpr char kHex[] = "0123456789abcdef";
        const std::uint8_t* p = c.take(static_cast<std::size_t>(dims[0]));
        std::string hex;
        for (std::int64_t k = 0; k < dims[0]; ++k) {
          hex += kHex[p[k] >> 4];
          hex += kHex[p[k] & 15];
        }
        out.emplace_back(prefix + m.name, hex);
        continue;
      }
      // Every element of the (possibly multi-dimensional) array in row-major order.
      std::vector<std::int64_t> index(dims.size(), 0);
      std::int64_t count = 1;
      for (std::int64_t d : dims) count *= d;
      for (std::int64_t k = 0; k < count; ++k) {
        std::string path = prefix + m.name;
        for (std::int64_t ix : index) {
          path += '[';
          path += std::to_string(ix);  // one piece at a time: GCC 12 mis-warns (-Wrestrict) on "[" + s
          path += ']';
        }
        if (nested) {
          self(self, *nested, path + ".");
        } else {
          std::int64_t v = 0;
          out.emplace_back(path, read_primitive(m.type, c, dims.empty() ? &v : nullptr));
          if (dims.empty()) ints[m.name] = v;
        }
        for (std::size_t d = dims.size(); d-- > 0;) {
          if (++index[d] < dims[d]) break;
          index[d] = 0;
        }
      }
    }
  };
  const SchemaStruct* s = find(name);
  if (!s) throw std::runtime_error(name + ": no such type in the schema");
  decode_struct(decode_struct, *s, "");
  if (c.remaining() != 0) throw std::runtime_error(name + ": message longer than its schema");
  return out;
}

const SchemaSet& zimp_schemas() {
  static const SchemaSet set(embedded_lcm_files());  // immutable after construction
  return set;
}

}  // namespace zimp::recorder
