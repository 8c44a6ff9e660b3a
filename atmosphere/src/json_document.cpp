// Strict JSON reading: a SAX handler that builds the DOM itself, so that it knows the JSON
// path of every value (for duplicate keys and overflowing numbers) and gets nlohmann's byte
// offset of syntax errors, which it turns into line:column.
#include "json_document.hpp"

#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/atmosphere/text_file.hpp"

namespace skylut::atmosphere::detail {

std::string join_path(std::string_view parent, std::string_view key) {
  std::string path(parent);
  if (!path.empty()) path += '.';
  path += key;
  return path;
}

namespace {

using nlohmann::json;

// The format nests three levels deep; anything far deeper is not an atmosphere, and a
// bound keeps recursive code (dump() in messages) away from stack exhaustion.
constexpr std::size_t max_depth = 64;

// 1-based line and column of the 0-based byte `offset`; the column counts UTF-8 characters
// (continuation bytes 10xxxxxx are skipped), which is what editors show.
std::pair<std::size_t, std::size_t> line_column(std::string_view text, std::size_t offset) {
  if (offset > text.size()) offset = text.size();
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  std::size_t column = 1;
  for (std::size_t i = line_start; i < offset; ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0u) != 0x80u) ++column;
  }
  return {line, column};
}

// nlohmann's what() is "[json.exception.parse_error.101] parse error at line 2, column 8:
// syntax error ..."; keep the part after the position, which we compute ourselves.
std::string strip_nlohmann_prefix(std::string message) {
  if (message.rfind("[json.exception.", 0) == 0) {
    const std::size_t close = message.find("] ");
    if (close != std::string::npos) message.erase(0, close + 2);
  }
  if (message.rfind("parse error", 0) == 0) {
    const std::size_t colon = message.find(": ");
    if (colon != std::string::npos) message.erase(0, colon + 2);
  }
  return message;
}

class DomBuilder final : public json::json_sax_t {
 public:
  DomBuilder(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  json& root() { return root_; }
  // Set when a handler returned false; the caller throws it.
  const std::string& error() const { return error_; }

  bool null() override { return add(nullptr); }
  bool boolean(bool value) override { return add(value); }
  bool number_integer(number_integer_t value) override { return add(value); }
  bool number_unsigned(number_unsigned_t value) override { return add(value); }
  bool number_float(number_float_t value, const string_t& token) override {
    // nlohmann reports overflow as a parse error (below); this guards other versions.
    if (!std::isfinite(value)) return fail(prefix() + ": " + not_finite(token));
    return add(value);
  }
  bool string(string_t& value) override { return add(std::move(value)); }
  bool binary(binary_t& value) override { return add(std::move(value)); }

  bool start_object(std::size_t) override { return open(json::object()); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& key) override {
    Frame& frame = frames_.back();
    if (frame.node->contains(key)) {
      return fail(prefix() + ": " + join_path(frame.path, key) +
                  " appears twice; each field may appear only once");
    }
    frame.key = key;
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    // `position` is the 1-based offset of the last character read: the offending one.
    const std::size_t offset = position > 0 ? position - 1 : 0;
    constexpr int number_overflow = 406;  // out_of_range.406: "number overflow parsing '1e999'"
    if (ex.id == number_overflow) {
      // Point at the number's first character rather than its last.
      const std::size_t start =
          position >= last_token.size() ? position - last_token.size() : offset;
      return fail(prefix(start) + ": " + not_finite(last_token));
    }
    return fail(prefix(offset) + ": malformed JSON: " + strip_nlohmann_prefix(ex.what()));
  }

 private:
  struct Frame {
    json* node;
    std::string path;  // JSON path of this container ("" for the document)
    std::string key;   // objects: key of the value being read
  };

  std::string prefix() const { return std::string(source_); }
  std::string prefix(std::size_t offset) const {
    const auto [line, column] = line_column(text_, offset);
    return std::string(source_) + ":" + std::to_string(line) + ":" + std::to_string(column);
  }

  // Path of the value being read now.
  std::string child_path() const {
    if (frames_.empty()) return "(top level)";
    const Frame& frame = frames_.back();
    if (frame.node->is_array()) return frame.path + "[" + std::to_string(frame.node->size()) + "]";
    return join_path(frame.path, frame.key);
  }

  std::string not_finite(std::string_view token) const {
    return child_path() + " = " + std::string(token) +
           " is out of range; allowed: finite numbers (this one overflows a double)";
  }

  bool fail(std::string message) {
    error_ = std::move(message);
    return false;
  }

  // Stores `value` where the parser is (document root, end of the array, or the current key)
  // and returns it. Pointers to open containers stay valid: a container is only ever the last
  // element of its parent array while it is open, and objects are node-based maps.
  json* place(json&& value) {
    if (frames_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Frame& frame = frames_.back();
    if (frame.node->is_array()) {
      frame.node->push_back(std::move(value));
      return &frame.node->back();
    }
    json& slot = (*frame.node)[frame.key];
    slot = std::move(value);
    return &slot;
  }

  bool add(json&& value) {
    place(std::move(value));
    return true;
  }

  bool open(json&& container) {
    if (frames_.size() >= max_depth) {
      return fail(prefix() + ": " + child_path() + " is nested more than " +
                  std::to_string(max_depth) + " levels deep; this is not an atmosphere");
    }
    std::string path = frames_.empty() ? std::string() : child_path();
    json* node = place(std::move(container));
    frames_.push_back(Frame{node, std::move(path), {}});
    return true;
  }

  bool close() {
    frames_.pop_back();
    return true;
  }

  std::string_view text_;
  std::string_view source_;
  json root_;
  std::vector<Frame> frames_;
  std::string error_;
};

}  // namespace

json parse_json_document(std::string_view text, std::string_view source) {
  // nlohmann's parser ends the document at a NUL byte and ignores what follows.
  if (const std::string nul = nul_byte_message(text, source); !nul.empty()) throw AtmosphereError(nul);
  DomBuilder builder(text, source);
  // strict = true: nothing but whitespace may follow the document. Comments are not JSON.
  if (!json::sax_parse(text.begin(), text.end(), &builder)) throw AtmosphereError(builder.error());
  return std::move(builder.root());
}

}  // namespace skylut::atmosphere::detail
