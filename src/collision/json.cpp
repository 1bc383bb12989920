#include "json.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <system_error>

#include "cyclik/kinematics/error.hpp"

namespace cyclik::internal {

const JsonValue* JsonValue::find(const std::string& key) const {
  for (const auto& member : object) {
    if (member.first == key) return &member.second;
  }
  return nullptr;
}

const char* jsonTypeName(JsonValue::Type type) {
  switch (type) {
    case JsonValue::Type::kNull:
      return "null";
    case JsonValue::Type::kBool:
      return "a boolean";
    case JsonValue::Type::kNumber:
      return "a number";
    case JsonValue::Type::kString:
      return "a string";
    case JsonValue::Type::kArray:
      return "an array";
    case JsonValue::Type::kObject:
      return "an object";
  }
  return "unknown";
}

namespace {

constexpr int kMaxDepth = 64;

class Parser {
 public:
  Parser(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  JsonValue document() {
    skipSpace();
    JsonValue value = parseValue(0);
    skipSpace();
    if (pos_ != text_.size()) fail("unexpected text after the JSON value");
    return value;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw Error(source_, "line " + std::to_string(line_) + ", column " + std::to_string(column_),
                "JSON syntax error: " + message);
  }

  bool atEnd() const { return pos_ >= text_.size(); }
  char peek() const { return atEnd() ? '\0' : text_[pos_]; }

  void advance() {
    if (text_[pos_] == '\n') {
      ++line_;
      column_ = 1;
    } else {
      ++column_;
    }
    ++pos_;
  }

  void skipSpace() {
    while (!atEnd()) {
      const char c = text_[pos_];
      if (c != ' ' && c != '\t' && c != '\n' && c != '\r') break;
      advance();
    }
  }

  void expect(char c, const char* what) {
    if (peek() != c) fail(std::string("expected ") + what);
    advance();
  }

  void literal(const char* word) {
    for (const char* p = word; *p != '\0'; ++p) {
      if (peek() != *p) fail(std::string("invalid literal, expected '") + word + "'");
      advance();
    }
  }

  JsonValue parseValue(int depth) {
    if (depth > kMaxDepth) fail("nesting deeper than 64 levels");
    JsonValue value;
    value.line = line_;
    value.column = column_;
    if (atEnd()) fail("unexpected end of the document");
    const char c = peek();
    if (c == '{') {
      value.type = JsonValue::Type::kObject;
      advance();
      skipSpace();
      if (peek() == '}') {
        advance();
        return value;
      }
      while (true) {
        skipSpace();
        if (peek() != '"') fail("expected a string key");
        const int key_line = line_;
        const int key_column = column_;
        std::string key = parseString();
        for (const auto& member : value.object) {
          if (member.first == key) {
            line_ = key_line;
            column_ = key_column;
            fail("duplicate key \"" + key + "\"");
          }
        }
        skipSpace();
        expect(':', "':' after a key");
        skipSpace();
        JsonValue member = parseValue(depth + 1);
        value.object.emplace_back(std::move(key), std::move(member));
        skipSpace();
        if (peek() == ',') {
          advance();
          continue;
        }
        expect('}', "',' or '}' in an object");
        return value;
      }
    }
    if (c == '[') {
      value.type = JsonValue::Type::kArray;
      advance();
      skipSpace();
      if (peek() == ']') {
        advance();
        return value;
      }
      while (true) {
        skipSpace();
        value.array.push_back(parseValue(depth + 1));
        skipSpace();
        if (peek() == ',') {
          advance();
          continue;
        }
        expect(']', "',' or ']' in an array");
        return value;
      }
    }
    if (c == '"') {
      value.type = JsonValue::Type::kString;
      value.string = parseString();
      return value;
    }
    if (c == 't') {
      literal("true");
      value.type = JsonValue::Type::kBool;
      value.boolean = true;
      return value;
    }
    if (c == 'f') {
      literal("false");
      value.type = JsonValue::Type::kBool;
      return value;
    }
    if (c == 'n') {
      literal("null");
      return value;
    }
    if (c == '-' || (c >= '0' && c <= '9')) {
      value.type = JsonValue::Type::kNumber;
      value.number = parseNumber();
      return value;
    }
    fail(std::string("unexpected character '") + c + "'");
  }

  static bool isDigit(char c) { return c >= '0' && c <= '9'; }

  double parseNumber() {
    const size_t start = pos_;
    if (peek() == '-') advance();
    if (peek() == '0') {
      advance();
    } else if (isDigit(peek())) {
      while (isDigit(peek())) advance();
    } else {
      fail("invalid number");
    }
    if (peek() == '.') {
      advance();
      if (!isDigit(peek())) fail("invalid number: a digit must follow '.'");
      while (isDigit(peek())) advance();
    }
    if (peek() == 'e' || peek() == 'E') {
      advance();
      if (peek() == '+' || peek() == '-') advance();
      if (!isDigit(peek())) fail("invalid number: a digit must follow the exponent");
      while (isDigit(peek())) advance();
    }
    double value = 0.0;
    const char* first = text_.data() + start;
    const char* last = text_.data() + pos_;
    const std::from_chars_result r = std::from_chars(first, last, value);
    if (r.ec == std::errc::result_out_of_range) {
      // Underflow reads as 0 (or a denormal) in every JSON reader; overflow is not finite.
      bool nonzero_digit = false;
      bool in_exponent = false;
      bool negative_exponent = false;
      for (const char* p = first; p != last; ++p) {
        if (*p == 'e' || *p == 'E') {
          in_exponent = true;
        } else if (in_exponent && *p == '-') {
          negative_exponent = true;
        } else if (!in_exponent && *p >= '1' && *p <= '9') {
          nonzero_digit = true;
        }
      }
      if (nonzero_digit && !negative_exponent) fail("number out of range (not finite)");
      return 0.0;
    }
    if (r.ec != std::errc() || r.ptr != last || !std::isfinite(value)) fail("invalid number");
    return value;
  }

  unsigned hex4() {
    unsigned code = 0;
    for (int k = 0; k < 4; ++k) {
      const char h = peek();
      unsigned digit = 0;
      if (h >= '0' && h <= '9') {
        digit = static_cast<unsigned>(h - '0');
      } else if (h >= 'a' && h <= 'f') {
        digit = static_cast<unsigned>(h - 'a' + 10);
      } else if (h >= 'A' && h <= 'F') {
        digit = static_cast<unsigned>(h - 'A' + 10);
      } else {
        fail("invalid \\u escape");
      }
      code = code * 16 + digit;
      advance();
    }
    return code;
  }

  static void appendUtf8(std::string& out, std::uint32_t code) {
    if (code < 0x80) {
      out += static_cast<char>(code);
    } else if (code < 0x800) {
      out += static_cast<char>(0xC0 | (code >> 6));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
      out += static_cast<char>(0xE0 | (code >> 12));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (code >> 18));
      out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    }
  }

  std::string parseString() {
    expect('"', "'\"'");
    std::string out;
    while (true) {
      if (atEnd()) fail("unterminated string");
      const char c = peek();
      if (c == '"') {
        advance();
        return out;
      }
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
      if (c != '\\') {
        out += c;
        advance();
        continue;
      }
      advance();
      const char e = peek();
      if (atEnd()) fail("unterminated string");
      advance();
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          std::uint32_t code = hex4();
          if (code >= 0xD800 && code <= 0xDBFF) {
            if (peek() != '\\') fail("unpaired surrogate in a \\u escape");
            advance();
            if (peek() != 'u') fail("unpaired surrogate in a \\u escape");
            advance();
            const std::uint32_t low = hex4();
            if (low < 0xDC00 || low > 0xDFFF) fail("unpaired surrogate in a \\u escape");
            code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
          } else if (code >= 0xDC00 && code <= 0xDFFF) {
            fail("unpaired surrogate in a \\u escape");
          }
          appendUtf8(out, code);
          break;
        }
        default:
          fail(std::string("invalid escape '\\") + e + "'");
      }
    }
  }

  const std::string& text_;
  const std::string& source_;
  size_t pos_ = 0;
  int line_ = 1;
  int column_ = 1;
};

}  // namespace

JsonValue parseJson(const std::string& text, const std::string& source) {
  return Parser(text, source).document();
}

std::string formatJsonNumber(double value) {
  char buffer[64];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, r.ptr);
}

std::string formatJsonString(const std::string& value) {
  std::string out = "\"";
  for (char c : value) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          static const char* const kHex = "0123456789abcdef";
          out += "\\u00";
          out += kHex[(c >> 4) & 0xF];
          out += kHex[c & 0xF];
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace cyclik::internal
