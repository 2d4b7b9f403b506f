#pragma once
// Reads the part of a DBC file (Vector CANdb++ syntax, as cantools loads it) that says where a
// signal's bits are: BU_ (nodes), BO_ (messages), SG_ (signals), SIG_VALTYPE_ (float signals)
// and VAL_ (value tables). Every other DBC statement is recognised and skipped; anything else
// is a parse error naming its line, so a typo cannot silently drop a message.
//
// Test-only code: std::string and std::vector are fine here; errors are still values.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace dfcov::test::dbc {

enum class ValueType : std::uint8_t { integer = 0, float32 = 1, float64 = 2 };

struct Signal {
  std::string name;
  std::string multiplexer;  // empty unless the SG_ line carries a multiplexer indicator
  unsigned start_bit = 0;   // little-endian signals: the least significant bit
  unsigned length_bits = 0;
  bool little_endian = true;  // @1 (Intel); @0 is big-endian (Motorola)
  bool is_signed = false;     // '-'
  ValueType value_type = ValueType::integer;  // from SIG_VALTYPE_
  double factor = 1.0;
  double offset = 0.0;
  double minimum = 0.0;
  double maximum = 0.0;
  std::string unit;
  std::vector<std::string> receivers;
  std::vector<std::pair<std::int64_t, std::string>> value_table;  // VAL_, in file order
  int line = 0;

  // The label VAL_ gives `raw`, or nullptr.
  const std::string* label(std::int64_t raw) const;
};

struct Message {
  std::uint32_t id = 0;  // as written: bit 31 set marks an extended (29-bit) id
  std::string name;
  unsigned dlc = 0;
  std::string sender;
  std::vector<Signal> signals;
  int line = 0;

  const Signal* find(const std::string& signal_name) const;
};

struct File {
  std::vector<std::string> nodes;  // BU_
  std::vector<Message> messages;

  const Message* find(std::uint32_t id) const;
  const Message* find(const std::string& message_name) const;
  bool has_node(const std::string& node) const;
};

struct ParseResult {
  bool ok = false;
  std::string error;  // "line N: ..." when !ok
  File file;
};

ParseResult parse(const std::string& text);

// Whole file into `text`; false with a reason in `error`.
bool read_text_file(const std::string& path, std::string& text, std::string& error);

// The physical value (raw · factor + offset) of a little-endian signal in a payload of
// `length_bytes` bytes. False with a reason if the signal is big-endian, does not fit in the
// payload, or has a float type of the wrong length.
bool extract(const Signal& signal, const std::uint8_t* data, std::size_t length_bytes, double& value,
             std::string& error);

}  // namespace dfcov::test::dbc
