#include "dbc_reader.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace dfcov::test::dbc {

namespace {

struct Token {
  std::string text;
  bool quoted = false;
};

// A statement: one line, or several while a quoted string is still open (CM_ may span lines).
struct Statement {
  std::vector<Token> tokens;
  int line = 0;
  bool indented = false;
};

bool is_punctuation(char c) {
  return c == ':' || c == '|' || c == '@' || c == '(' || c == ')' || c == '[' || c == ']' || c == ',' ||
         c == ';';
}
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// Splits the whole text into statements. False on an unterminated string.
bool split_statements(const std::string& text, std::vector<Statement>& out, std::string& error) {
  int line = 1;
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n) {
    Statement st;
    st.line = line;
    st.indented = text[i] == ' ' || text[i] == '\t';
    // Tokens up to the end of the line, or past it while inside a string.
    while (i < n && text[i] != '\n') {
      const char c = text[i];
      if (is_space(c)) {
        ++i;
      } else if (c == '"') {
        Token t;
        t.quoted = true;
        const int opened_line = line;
        ++i;
        while (i < n && text[i] != '"') {
          if (text[i] == '\\' && i + 1 < n) ++i;  // \" inside a string
          if (text[i] == '\n') ++line;
          t.text.push_back(text[i]);
          ++i;
        }
        if (i >= n) {
          error = "line " + std::to_string(opened_line) + ": string never closed";
          return false;
        }
        ++i;
        st.tokens.push_back(t);
      } else if (is_punctuation(c)) {
        st.tokens.push_back(Token{std::string(1, c), false});
        ++i;
      } else {
        Token t;
        while (i < n && !is_space(text[i]) && !is_punctuation(text[i]) && text[i] != '"') t.text.push_back(text[i++]);
        st.tokens.push_back(t);
      }
    }
    if (i < n) {
      ++i;  // the newline
      ++line;
    }
    if (!st.tokens.empty()) out.push_back(st);
  }
  return true;
}

bool parse_u64(const std::string& s, std::uint64_t& value) {
  if (s.empty() || s[0] == '-' || s[0] == '+') return false;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (errno != 0 || end == s.c_str() || *end != '\0') return false;
  value = v;
  return true;
}
bool parse_i64(const std::string& s, std::int64_t& value) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || errno != 0 || end == s.c_str() || *end != '\0') return false;
  value = v;
  return true;
}
bool parse_double(const std::string& s, double& value) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || errno != 0 || end == s.c_str() || *end != '\0') return false;
  value = v;
  return true;
}
bool is_identifier(const Token& t) {
  if (t.quoted || t.text.empty()) return false;
  const char c0 = t.text[0];
  if (!(c0 == '_' || (c0 >= 'A' && c0 <= 'Z') || (c0 >= 'a' && c0 <= 'z'))) return false;
  for (char c : t.text) {
    if (!(c == '_' || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'))) return false;
  }
  return true;
}

// Walks the tokens of one statement, remembering what was expected where it went wrong.
class Cursor {
 public:
  explicit Cursor(const Statement& st) : st_(st) {}
  bool at_end() const { return at_ >= st_.tokens.size(); }
  const Token* peek() const { return at_end() ? nullptr : &st_.tokens[at_]; }
  bool punct(char c) {
    const Token* t = peek();
    if (t == nullptr || t->quoted || t->text.size() != 1 || t->text[0] != c) return false;
    ++at_;
    return true;
  }
  bool identifier(std::string& out) {
    const Token* t = peek();
    if (t == nullptr || !is_identifier(*t)) return false;
    out = t->text;
    ++at_;
    return true;
  }
  bool u64(std::uint64_t& out) {
    const Token* t = peek();
    if (t == nullptr || t->quoted || !parse_u64(t->text, out)) return false;
    ++at_;
    return true;
  }
  bool i64(std::int64_t& out) {
    const Token* t = peek();
    if (t == nullptr || t->quoted || !parse_i64(t->text, out)) return false;
    ++at_;
    return true;
  }
  bool number(double& out) {
    const Token* t = peek();
    if (t == nullptr || t->quoted || !parse_double(t->text, out)) return false;
    ++at_;
    return true;
  }
  bool word(std::string& out) {
    const Token* t = peek();
    if (t == nullptr || t->quoted) return false;
    out = t->text;
    ++at_;
    return true;
  }
  bool quoted(std::string& out) {
    const Token* t = peek();
    if (t == nullptr || !t->quoted) return false;
    out = t->text;
    ++at_;
    return true;
  }
  std::string fail(const std::string& what) const {
    std::string got = at_end() ? std::string("end of statement") : "'" + st_.tokens[at_].text + "'";
    return "line " + std::to_string(st_.line) + ": " + what + ", got " + got;
  }

 private:
  const Statement& st_;
  std::size_t at_ = 1;  // after the keyword
};

// Statements this reader does not need but a valid DBC may hold.
bool is_skipped_keyword(const std::string& k) {
  static const char* const kSkipped[] = {
      "VERSION",    "BS_",          "CM_",         "BA_DEF_",      "BA_DEF_DEF_", "BA_",
      "VAL_TABLE_", "BO_TX_BU_",    "SIG_GROUP_",  "EV_",          "ENVVAR_DATA_", "SGTYPE_",
      "SGTYPE_VAL_", "SIG_TYPE_REF_", "SG_MUL_VAL_", "BA_DEF_REL_", "BA_REL_",     "BA_DEF_DEF_REL_",
      "BU_SG_REL_", "BU_EV_REL_",   "BU_BO_REL_",  "CAT_DEF_",     "CAT_",        "FILTER",
      "NS_DESC_",   "SIGTYPE_VALTYPE_", "BA_DEF_SGTYPE_", "BA_SGTYPE_", "EV_DATA_"};
  for (const char* s : kSkipped) {
    if (k == s) return true;
  }
  return false;
}

std::string parse_nodes(const Statement& st, File& file) {
  Cursor c(st);
  if (!c.punct(':')) return c.fail("BU_ expects ':'");
  std::string node;
  while (c.identifier(node)) file.nodes.push_back(node);
  if (!c.at_end()) return c.fail("BU_ expects node names");
  return {};
}

// BO_ <id> <name>: <dlc> <sender>
std::string parse_message(const Statement& st, File& file) {
  Cursor c(st);
  Message m;
  m.line = st.line;
  std::uint64_t id = 0;
  std::uint64_t dlc = 0;
  if (!c.u64(id) || id > 0xFFFFFFFFull) return c.fail("BO_ expects a decimal id");
  if (!c.identifier(m.name)) return c.fail("BO_ expects a message name");
  if (!c.punct(':')) return c.fail("BO_ expects ':' after the name");
  if (!c.u64(dlc) || dlc > 64) return c.fail("BO_ expects a DLC");
  if (!c.identifier(m.sender)) return c.fail("BO_ expects a sender node");
  if (!c.at_end()) return c.fail("BO_ expects nothing after the sender");
  m.id = static_cast<std::uint32_t>(id);
  m.dlc = static_cast<unsigned>(dlc);
  const std::string at = "line " + std::to_string(st.line) + ": ";
  for (const Message& other : file.messages) {
    if (other.id == m.id) return at + "BO_ id " + std::to_string(id) + " already used by " + other.name;
    if (other.name == m.name) return at + "BO_ name " + m.name + " used twice";
  }
  file.messages.push_back(m);
  return {};
}

// SG_ <name> [mux] : <start>|<length>@<order><sign> (<factor>,<offset>) [<min>|<max>] "<unit>" <receivers>
std::string parse_signal(const Statement& st, Message& m) {
  Cursor c(st);
  Signal s;
  s.line = st.line;
  if (!c.identifier(s.name)) return c.fail("SG_ expects a signal name");
  if (!c.punct(':')) {
    if (!c.word(s.multiplexer) || !c.punct(':')) return c.fail("SG_ expects ':' after the name");
  }
  std::uint64_t start = 0;
  std::uint64_t length = 0;
  std::string order_sign;
  if (!c.u64(start) || start > 511) return c.fail("SG_ expects a start bit");
  if (!c.punct('|')) return c.fail("SG_ expects '|' between start bit and length");
  if (!c.u64(length) || length == 0 || length > 64) return c.fail("SG_ expects a length of 1 to 64 bits");
  if (!c.punct('@')) return c.fail("SG_ expects '@' before the byte order");
  if (!c.word(order_sign) || order_sign.size() != 2 || (order_sign[0] != '0' && order_sign[0] != '1') ||
      (order_sign[1] != '+' && order_sign[1] != '-')) {
    return c.fail("SG_ expects byte order and sign (1+, 1-, 0+ or 0-)");
  }
  if (!c.punct('(') || !c.number(s.factor) || !c.punct(',') || !c.number(s.offset) || !c.punct(')')) {
    return c.fail("SG_ expects (factor,offset)");
  }
  if (!c.punct('[') || !c.number(s.minimum) || !c.punct('|') || !c.number(s.maximum) || !c.punct(']')) {
    return c.fail("SG_ expects [minimum|maximum]");
  }
  if (!c.quoted(s.unit)) return c.fail("SG_ expects a quoted unit");
  std::string receiver;
  if (!c.identifier(receiver)) return c.fail("SG_ expects at least one receiver");
  s.receivers.push_back(receiver);
  while (c.punct(',')) {
    if (!c.identifier(receiver)) return c.fail("SG_ expects a receiver after ','");
    s.receivers.push_back(receiver);
  }
  if (!c.at_end()) return c.fail("SG_ expects nothing after the receivers");
  s.start_bit = static_cast<unsigned>(start);
  s.length_bits = static_cast<unsigned>(length);
  s.little_endian = order_sign[0] == '1';
  s.is_signed = order_sign[1] == '-';
  if (m.find(s.name) != nullptr) {
    return "line " + std::to_string(st.line) + ": signal " + s.name + " twice in " + m.name;
  }
  m.signals.push_back(s);
  return {};
}

Signal* find_signal(File& file, std::uint64_t id, const std::string& name) {
  for (Message& m : file.messages) {
    if (m.id != id) continue;
    for (Signal& s : m.signals) {
      if (s.name == name) return &s;
    }
  }
  return nullptr;
}

// SIG_VALTYPE_ <id> <signal> : <1|2> ;
std::string parse_value_type(const Statement& st, File& file) {
  Cursor c(st);
  std::uint64_t id = 0;
  std::uint64_t type = 0;
  std::string name;
  if (!c.u64(id)) return c.fail("SIG_VALTYPE_ expects a message id");
  if (!c.identifier(name)) return c.fail("SIG_VALTYPE_ expects a signal name");
  c.punct(':');  // optional in some writers
  if (!c.u64(type) || type > 2) return c.fail("SIG_VALTYPE_ expects 0, 1 (float32) or 2 (float64)");
  if (!c.punct(';') || !c.at_end()) return c.fail("SIG_VALTYPE_ expects ';'");
  Signal* s = find_signal(file, id, name);
  if (s == nullptr) {
    return "line " + std::to_string(st.line) + ": SIG_VALTYPE_ names signal " + name + " of message " +
           std::to_string(id) + ", which no BO_ above defines";
  }
  s->value_type = static_cast<ValueType>(type);
  return {};
}

// VAL_ <id> <signal> (<value> "<label>")* ;   (VAL_ <env var> ... is skipped)
std::string parse_values(const Statement& st, File& file) {
  Cursor c(st);
  std::uint64_t id = 0;
  std::string name;
  if (!c.u64(id)) return {};  // a value table of an environment variable
  if (!c.identifier(name)) return c.fail("VAL_ expects a signal name");
  Signal* s = find_signal(file, id, name);
  if (s == nullptr) {
    return "line " + std::to_string(st.line) + ": VAL_ names signal " + name + " of message " + std::to_string(id) +
           ", which no BO_ above defines";
  }
  std::vector<std::pair<std::int64_t, std::string>> table;
  std::int64_t value = 0;
  std::string label;
  while (c.i64(value)) {
    if (!c.quoted(label)) return c.fail("VAL_ expects a quoted label after each value");
    table.emplace_back(value, label);
  }
  if (!c.punct(';') || !c.at_end()) return c.fail("VAL_ expects value/label pairs and ';'");
  s->value_table = table;
  return {};
}

}  // namespace

const std::string* Signal::label(std::int64_t raw) const {
  for (const auto& entry : value_table) {
    if (entry.first == raw) return &entry.second;
  }
  return nullptr;
}

const Signal* Message::find(const std::string& signal_name) const {
  for (const Signal& s : signals) {
    if (s.name == signal_name) return &s;
  }
  return nullptr;
}

const Message* File::find(std::uint32_t id) const {
  for (const Message& m : messages) {
    if (m.id == id) return &m;
  }
  return nullptr;
}

const Message* File::find(const std::string& message_name) const {
  for (const Message& m : messages) {
    if (m.name == message_name) return &m;
  }
  return nullptr;
}

bool File::has_node(const std::string& node) const {
  for (const std::string& n : nodes) {
    if (n == node) return true;
  }
  return false;
}

ParseResult parse(const std::string& text) {
  ParseResult result;
  std::vector<Statement> statements;
  if (!split_statements(text, statements, result.error)) return result;
  bool in_namespace_list = false;  // the indented keyword list after "NS_ :"
  Message* open_message = nullptr;  // SG_ lines belong to the BO_ right above them
  for (const Statement& st : statements) {
    const Token& head = st.tokens[0];
    if (in_namespace_list && st.indented) continue;
    in_namespace_list = false;
    std::string error;
    if (head.quoted) {
      error = "line " + std::to_string(st.line) + ": a statement cannot start with a string";
    } else if (head.text == "NS_") {
      in_namespace_list = true;
    } else if (head.text == "BU_") {
      error = parse_nodes(st, result.file);
    } else if (head.text == "BO_") {
      error = parse_message(st, result.file);
      open_message = error.empty() ? &result.file.messages.back() : nullptr;
      if (error.empty()) continue;
    } else if (head.text == "SG_") {
      if (open_message == nullptr) {
        error = "line " + std::to_string(st.line) + ": SG_ outside a message (no BO_ right above it)";
      } else {
        error = parse_signal(st, *open_message);
        if (error.empty()) continue;
      }
    } else if (head.text == "SIG_VALTYPE_") {
      error = parse_value_type(st, result.file);
    } else if (head.text == "VAL_") {
      error = parse_values(st, result.file);
    } else if (!is_skipped_keyword(head.text)) {
      error = "line " + std::to_string(st.line) + ": unknown statement '" + head.text + "'";
    }
    if (!error.empty()) {
      result.error = error;
      return result;
    }
    open_message = nullptr;
  }
  result.ok = true;
  return result;
}

bool read_text_file(const std::string& path, std::string& text, std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    error = "cannot open " + path + ": " + std::strerror(errno);
    return false;
  }
  text.clear();
  char buffer[4096];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, got);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) {
    error = "cannot read " + path;
    return false;
  }
  return true;
}

bool extract(const Signal& signal, const std::uint8_t* data, std::size_t length_bytes, double& value,
             std::string& error) {
  if (!signal.little_endian) {
    error = "big-endian (@0) signal; ODrive payloads are little-endian";
    return false;
  }
  if (signal.start_bit + signal.length_bits > 8 * length_bytes) {
    const unsigned last_bit = signal.start_bit + signal.length_bits - 1;
    error = "bits " + std::to_string(signal.start_bit) + ".." + std::to_string(last_bit) + " do not fit in a payload of " +
            std::to_string(length_bytes) + " bytes";
    return false;
  }
  // Intel order: bit k of the signal is bit (start + k) of the payload read as one
  // little-endian integer.
  std::uint64_t raw = 0;
  for (unsigned k = 0; k < signal.length_bits; ++k) {
    const unsigned bit = signal.start_bit + k;
    const std::uint64_t b = (data[bit / 8] >> (bit % 8)) & 1u;
    raw |= b << k;
  }
  double number = 0.0;
  switch (signal.value_type) {
    case ValueType::float32: {
      if (signal.length_bits != 32) {
        error = "float32 signal of " + std::to_string(signal.length_bits) + " bits";
        return false;
      }
      const auto bits = static_cast<std::uint32_t>(raw);
      float f = 0.0f;
      std::memcpy(&f, &bits, sizeof f);
      number = static_cast<double>(f);
      break;
    }
    case ValueType::float64: {
      if (signal.length_bits != 64) {
        error = "float64 signal of " + std::to_string(signal.length_bits) + " bits";
        return false;
      }
      std::memcpy(&number, &raw, sizeof number);
      break;
    }
    case ValueType::integer:
      if (signal.is_signed) {
        const std::uint64_t sign = std::uint64_t{1} << (signal.length_bits - 1);
        if (signal.length_bits < 64 && (raw & sign) != 0) raw |= ~((sign << 1) - 1);  // sign-extend
        std::int64_t as_signed = 0;
        std::memcpy(&as_signed, &raw, sizeof as_signed);
        number = static_cast<double>(as_signed);
      } else {
        number = static_cast<double>(raw);
      }
      break;
  }
  value = number * signal.factor + signal.offset;
  return true;
}

}  // namespace dfcov::test::dbc
