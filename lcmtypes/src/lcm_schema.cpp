#include "zimp/lcm_schema.hpp"

#include <array>
#include <charconv>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace zimp {

// Generated at build time from lcmtypes/*.lcm (lcmtypes/CMakeLists.txt).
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

std::uint32_t load_be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

std::uint64_t load_be64(const std::uint8_t* p) { return (std::uint64_t{load_be32(p)} << 32) | load_be32(p + 4); }

std::optional<WireKind> primitive_kind(std::string_view type) {
  static constexpr std::pair<std::string_view, WireKind> kKinds[] = {
      {"int8_t", WireKind::kInt8},   {"byte", WireKind::kByte},   {"boolean", WireKind::kBoolean},
      {"int16_t", WireKind::kInt16}, {"int32_t", WireKind::kInt32}, {"int64_t", WireKind::kInt64},
      {"float", WireKind::kFloat},   {"double", WireKind::kDouble}, {"string", WireKind::kString}};
  for (const auto& [name, kind] : kKinds) {
    if (name == type) return kind;
  }
  return std::nullopt;
}

// Bytes of a fixed-size primitive; a string's minimum (length word and NUL).
std::size_t wire_bytes(WireKind k) {
  switch (k) {
    case WireKind::kInt8:
    case WireKind::kByte:
    case WireKind::kBoolean: return 1;
    case WireKind::kInt16: return 2;
    case WireKind::kInt32:
    case WireKind::kFloat: return 4;
    case WireKind::kInt64:
    case WireKind::kDouble: return 8;
    case WireKind::kString: return 5;
    case WireKind::kStruct: return 0;
  }
  return 0;
}

bool is_integer(WireKind k) {
  return k == WireKind::kInt8 || k == WireKind::kByte || k == WireKind::kInt16 || k == WireKind::kInt32 ||
         k == WireKind::kInt64;
}

// Array sizes refer to earlier scalars of the same struct; kMaxMembers bounds the values a walk
// keeps per struct level on the stack (our largest type has fewer than 30 members).
constexpr std::size_t kMaxMembers = 64;
using MemberInts = std::array<std::int64_t, kMaxMembers>;

std::int64_t read_integer(WireKind k, const std::uint8_t* p) {
  switch (k) {
    case WireKind::kInt8: return static_cast<std::int8_t>(p[0]);
    case WireKind::kByte: return p[0];
    case WireKind::kInt16: return static_cast<std::int16_t>((p[0] << 8) | p[1]);
    case WireKind::kInt32: return static_cast<std::int32_t>(load_be32(p));
    case WireKind::kInt64: return static_cast<std::int64_t>(load_be64(p));
    default: return 0;
  }
}

// The element count of member `m` (product of its dimensions), or -1 when a size is negative or
// the count could not fit in `budget` elements.
std::int64_t element_count(const SchemaMember& m, const MemberInts& ints, std::int64_t budget) {
  std::int64_t count = 1;
  for (const SchemaMember::Size& d : m.sizes) {
    const std::int64_t n = d.member >= 0 ? ints[static_cast<std::size_t>(d.member)] : d.fixed;
    if (n < 0) return -1;
    if (n == 0) return 0;
    if (count > budget / n) return -1;
    count *= n;
  }
  return count <= budget ? count : -1;
}

// Walks one struct from `at`; false at the first field that does not fit. With `offsets`, each
// member's first byte into offsets[member] (this level only).
bool walk(const SchemaStruct& s, const std::uint8_t* data, std::size_t size, std::size_t& at,
          std::size_t* offsets = nullptr) {
  MemberInts ints{};
  for (std::size_t mi = 0; mi < s.members.size(); ++mi) {
    const SchemaMember& m = s.members[mi];
    if (offsets != nullptr) offsets[mi] = at;
    const std::size_t left = size - at;
    if (m.fixed_bytes > 0) {  // most members: no counts to check
      if (left < m.fixed_bytes) return false;
      if (m.sizes.empty() && is_integer(m.kind)) ints[mi] = read_integer(m.kind, data + at);
      at += m.fixed_bytes;
    } else if (m.kind == WireKind::kStruct) {
      // A nested element takes at least one byte or its minimum, so the count is bounded by what is left.
      const auto per = static_cast<std::int64_t>(std::max<std::size_t>(1, m.nested->min_encoded_size));
      const std::int64_t count = element_count(m, ints, static_cast<std::int64_t>(left) / per);
      if (count < 0) return false;
      for (std::int64_t k = 0; k < count; ++k) {
        if (!walk(*m.nested, data, size, at)) return false;
      }
    } else if (m.kind == WireKind::kString) {
      const std::int64_t count = element_count(m, ints, static_cast<std::int64_t>(left / 5));
      if (count < 0) return false;
      for (std::int64_t k = 0; k < count; ++k) {
        if (size - at < 4) return false;
        const std::uint32_t len = load_be32(data + at);  // counts the NUL, so never 0
        if (len == 0 || len > size - at - 4) return false;
        at += 4 + len;
      }
    } else {
      const std::size_t bytes = wire_bytes(m.kind);
      const std::int64_t count = element_count(m, ints, static_cast<std::int64_t>(left / bytes));
      if (count < 0) return false;
      if (m.sizes.empty() && is_integer(m.kind)) ints[mi] = read_integer(m.kind, data + at);
      at += static_cast<std::size_t>(count) * bytes;
    }
  }
  return true;
}

std::string format_double(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The primitive at `p` into `v` (the walk has already proved its bytes are there); returns the
// bytes it took.
std::size_t read_primitive(WireKind k, const std::uint8_t* p, FieldValue& v) {
  switch (k) {
    case WireKind::kFloat: {
      const std::uint32_t bits = load_be32(p);
      float f;
      std::memcpy(&f, &bits, 4);
      v.form = FieldValue::Form::kReal;
      v.real = f;
      return 4;
    }
    case WireKind::kDouble: {
      const std::uint64_t bits = load_be64(p);
      std::memcpy(&v.real, &bits, 8);
      v.form = FieldValue::Form::kReal;
      return 8;
    }
    case WireKind::kString: {
      const std::uint32_t n = load_be32(p);  // includes the terminating NUL
      v.form = FieldValue::Form::kText;
      v.text.assign(reinterpret_cast<const char*>(p + 4), n - 1);
      return 4 + n;
    }
    case WireKind::kBoolean:
      v.form = FieldValue::Form::kInteger;
      v.integer = static_cast<std::int8_t>(p[0]);
      return 1;
    default:
      v.form = FieldValue::Form::kInteger;
      v.integer = read_integer(k, p);
      return wire_bytes(k);
  }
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
  resolve();
}

void SchemaSet::resolve() {
  for (auto& [name, s] : structs_) {
    if (s.members.size() > kMaxMembers) throw std::runtime_error(name + ": more than 64 members");
    for (SchemaMember& m : s.members) {
      const std::string where = name + "." + m.name;
      if (const auto kind = primitive_kind(m.type)) {
        m.kind = *kind;
      } else {
        const auto it = structs_.find(m.type);
        if (it == structs_.end()) throw std::runtime_error(where + ": unknown type " + m.type);
        m.kind = WireKind::kStruct;
        m.nested = &it->second;
      }
      m.sizes.clear();
      for (const std::string& d : m.dims) {
        SchemaMember::Size size;
        if (std::isdigit(static_cast<unsigned char>(d[0]))) {
          size.fixed = std::stoll(d);
        } else {
          for (std::size_t k = 0; k < s.members.size() && s.members[k].name != m.name; ++k) {
            if (s.members[k].name == d && s.members[k].dims.empty()) size.member = static_cast<int>(k);
          }
          const bool integer = size.member >= 0 && primitive_kind(s.members[static_cast<std::size_t>(size.member)].type) &&
                               is_integer(*primitive_kind(s.members[static_cast<std::size_t>(size.member)].type));
          if (!integer) throw std::runtime_error(where + ": array size " + d + " is not an earlier integer member");
        }
        m.sizes.push_back(size);
      }
      if (m.kind != WireKind::kStruct && m.kind != WireKind::kString) {
        m.fixed_bytes = wire_bytes(m.kind);
        for (const SchemaMember::Size& d : m.sizes) m.fixed_bytes = d.member >= 0 ? 0 : m.fixed_bytes * static_cast<std::size_t>(d.fixed);
      }
    }
  }
  // Minimum sizes, innermost first: LCM has no recursive types, so repeating until nothing
  // changes settles in as many rounds as the nesting is deep.
  for (std::size_t round = 0; round <= structs_.size(); ++round) {
    bool changed = false;
    for (auto& [name, s] : structs_) {
      std::size_t total = 0;
      for (const SchemaMember& m : s.members) {
        std::size_t count = 1;
        for (const SchemaMember::Size& d : m.sizes) count *= d.member >= 0 ? 0 : static_cast<std::size_t>(d.fixed);
        total += count * (m.kind == WireKind::kStruct ? m.nested->min_encoded_size : wire_bytes(m.kind));
      }
      changed |= total != s.min_encoded_size;
      s.min_encoded_size = total;
    }
    if (!changed) break;
  }
}

const SchemaStruct* SchemaSet::find(std::string_view name) const {
  const auto it = structs_.find(name);
  return it == structs_.end() ? nullptr : &it->second;
}

std::optional<std::size_t> SchemaSet::encoded_size(std::string_view name, const std::uint8_t* data,
                                                   std::size_t size) const {
  const SchemaStruct* s = find(name);
  return s ? encoded_size(*s, data, size) : std::nullopt;
}

std::optional<std::size_t> SchemaSet::encoded_size(const SchemaStruct& s, const std::uint8_t* data, std::size_t size) {
  if (size < 8) return std::nullopt;
  std::size_t at = 8;  // the type hash; nested structs carry none
  if (!walk(s, data, size, at)) return std::nullopt;
  return at;
}

std::optional<std::size_t> SchemaSet::member_offsets(const SchemaStruct& s, const std::uint8_t* data, std::size_t size,
                                                     std::span<std::size_t> offsets) {
  if (size < 8 || offsets.size() < s.members.size()) return std::nullopt;
  std::size_t at = 8;
  if (!walk(s, data, size, at, offsets.data())) return std::nullopt;
  return at;
}

std::optional<double> FieldValue::number() const {
  switch (form) {
    case Form::kInteger: return static_cast<double>(integer);
    case Form::kReal: return real;
    case Form::kText: return std::nullopt;
  }
  return std::nullopt;
}

std::string FieldValue::to_text() const {
  switch (form) {
    case Form::kInteger: return std::to_string(integer);
    case Form::kReal: return format_double(real);
    case Form::kText: return text;
  }
  return text;
}

bool FieldValue::same_value(const FieldValue& o) const {
  if (form != o.form) return false;
  switch (form) {
    case Form::kInteger: return integer == o.integer;
    case Form::kReal: return std::memcmp(&real, &o.real, sizeof real) == 0;
    case Form::kText: return text == o.text;
  }
  return false;
}

std::vector<FieldValue> SchemaSet::decode_values(std::string_view name, const std::uint8_t* data, std::size_t size) const {
  std::vector<FieldValue> out;
  decode_values(name, data, size, out);
  return out;
}

void SchemaSet::decode_values(std::string_view name, const std::uint8_t* data, std::size_t size,
                              std::vector<FieldValue>& out) const {
  const SchemaStruct* s = find(name);
  if (!s) throw std::runtime_error(std::string(name) + ": no such type in the schema");
  const auto exact = encoded_size(name, data, size);
  if (!exact) throw std::runtime_error(std::string(name) + ": message shorter than its schema");
  if (*exact != size) throw std::runtime_error(std::string(name) + ": message longer than its schema");

  std::size_t used = 0;  // out[0, used) are this message's fields
  auto next_field = [&]() -> FieldValue& {
    if (used == out.size()) out.emplace_back();
    FieldValue& v = out[used++];
    v.text.clear();
    return v;
  };
  std::size_t at = 8;
  std::string path;  // the column being named, built in place: a message has thousands of them
  auto append_index = [&path](std::int64_t ix) {
    char digits[24];
    const auto end = std::to_chars(digits, digits + sizeof digits, ix).ptr;
    path += '[';
    path.append(digits, end);
    path += ']';
  };
  // Recursive descent over the schema, naming each value by its path. The walk above proved
  // every count and length fits, so no bounds are checked again here.
  auto decode_struct = [&](auto&& self, const SchemaStruct& st) -> void {
    const std::size_t prefix = path.size();
    MemberInts ints{};
    std::vector<std::int64_t> dims, index;
    for (std::size_t mi = 0; mi < st.members.size(); ++mi) {
      const SchemaMember& m = st.members[mi];
      dims.clear();
      for (const SchemaMember::Size& d : m.sizes) dims.push_back(d.member >= 0 ? ints[static_cast<std::size_t>(d.member)] : d.fixed);
      path.resize(prefix);
      path += m.name;
      if (m.kind == WireKind::kByte && dims.size() == 1) {  // a blob (an octree): one hex column, not thousands
        static constexpr char kHex[] = "0123456789abcdef";
        FieldValue& v = next_field();
        v.column = path;
        v.form = FieldValue::Form::kText;
        v.text.reserve(static_cast<std::size_t>(2 * dims[0]));
        for (std::int64_t k = 0; k < dims[0]; ++k, ++at) {
          v.text += kHex[data[at] >> 4];
          v.text += kHex[data[at] & 15];
        }
        continue;
      }
      // Every element of the (possibly multi-dimensional) array in row-major order.
      index.assign(dims.size(), 0);
      const std::size_t member_end = path.size();
      std::int64_t count = 1;
      for (std::int64_t d : dims) count *= d;
      for (std::int64_t k = 0; k < count; ++k) {
        path.resize(member_end);
        for (std::int64_t ix : index) append_index(ix);
        if (m.kind == WireKind::kStruct) {
          path += '.';
          self(self, *m.nested);
        } else {
          if (dims.empty() && is_integer(m.kind)) ints[mi] = read_integer(m.kind, data + at);
          FieldValue& v = next_field();
          v.column = path;
          at += read_primitive(m.kind, data + at, v);
        }
        for (std::size_t d = dims.size(); d-- > 0;) {
          if (++index[d] < dims[d]) break;
          index[d] = 0;
        }
      }
    }
    path.resize(prefix);
  };
  decode_struct(decode_struct, *s);
  out.resize(used);
}

std::vector<std::pair<std::string, std::string>> SchemaSet::decode(std::string_view name, const std::uint8_t* data,
                                                                   std::size_t size) const {
  std::vector<FieldValue> values = decode_values(name, data, size);
  std::vector<std::pair<std::string, std::string>> out;
  out.reserve(values.size());
  for (FieldValue& v : values) out.emplace_back(std::move(v.column), v.to_text());
  return out;
}

const SchemaSet& zimp_schemas() {
  static const SchemaSet set(embedded_lcm_files());  // immutable after construction
  return set;
}

}  // namespace zimp
