// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/io/json.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <exception>
#include <limits>

#include "sift/io/error.hpp"
#include "sift/io/limits.hpp"
#include "sift/io/quote.hpp"
#include "sift/io/signal.hpp"
#include "sift/io/transaction.hpp"

namespace sift::io {
namespace {

using nlohmann::json;

/// The library's DOM builder, except that a parse error is recorded (with the byte offset the
/// lexer had reached) instead of thrown, so that the message can name the line and column.
class Recorder : public nlohmann::json_sax<json> {
 public:
  explicit Recorder(json& root) : dom_(root, /*allow_exceptions=*/false) {}

  bool null() override { return dom_.null(); }
  bool boolean(bool v) override { return dom_.boolean(v); }
  bool number_integer(number_integer_t v) override { return dom_.number_integer(v); }
  bool number_unsigned(number_unsigned_t v) override { return dom_.number_unsigned(v); }
  bool number_float(number_float_t v, const string_t& s) override {
    return dom_.number_float(v, s);
  }
  bool string(string_t& v) override { return dom_.string(v); }
  bool binary(binary_t& v) override { return dom_.binary(v); }
  bool start_object(std::size_t n) override { return dom_.start_object(n); }
  bool key(string_t& v) override { return dom_.key(v); }
  bool end_object() override { return dom_.end_object(); }
  bool start_array(std::size_t n) override { return dom_.start_array(n); }
  bool end_array() override { return dom_.end_array(); }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    failed = true;
    offset = position;
    token = last_token;
    id = ex.id;
    what = ex.what();
    return false;
  }

  bool failed = false;
  std::size_t offset = 0;
  std::string token;
  int id = 0;
  std::string what;

 private:
  nlohmann::detail::json_sax_dom_parser<json> dom_;
};

/// The library's message without its "[json.exception.x.N] " tag and "parse error at line L,
/// column C: " prefix (Sift gives the position itself), printable and of bounded length.
std::string problem_of(const std::string& what) {
  std::string_view s(what);
  if (!s.empty() && s.front() == '[') {
    const auto close = s.find("] ");
    if (close != std::string_view::npos) s.remove_prefix(close + 2);
  }
  if (s.rfind("parse error", 0) == 0) {
    const auto colon = s.find(": ");
    if (colon != std::string_view::npos) s.remove_prefix(colon + 2);
  }
  std::string out = printable(s.substr(0, 200));
  if (s.size() > 200) out += "...";
  return out;
}

}  // namespace

TextPosition position_of(std::string_view text, std::size_t offset) noexcept {
  offset = std::min(offset, text.size());
  const std::string_view before = text.substr(0, offset);
  TextPosition p;
  p.line = 1 + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
  const auto nl = before.rfind('\n');
  p.column = 1 + (nl == std::string_view::npos ? offset : offset - nl - 1);
  return p;
}

json parse_json(std::string_view text, const std::string& name) {
  const std::string where = printable(name);
  json root;
  Recorder rec(root);
  try {
    json::sax_parse(text, &rec, json::input_format_t::json, /*strict=*/true);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // The SAX interface reports errors through parse_error(); anything thrown is unexpected.
    throw Error(fmt::format("{}: cannot be read as JSON: {}", where, problem_of(e.what())));
  }
  if (!rec.failed) return root;
  std::string problem;
  // The lexer has read up to `offset`: one past the byte it stopped at (one past the end at
  // the end of input). A number out of range is named by its first digit: the token is the
  // number's text, which ends at the offset.
  std::size_t at = rec.offset;
  const std::size_t n = rec.token.size();
  if (rec.id == 406 && n > 0 && rec.offset >= n && rec.offset <= text.size() &&
      text.substr(rec.offset - n, n) == rec.token) {
    at = rec.offset - n + 1;
  }
  if (rec.id == 406) {
    problem = fmt::format("number {} is out of range (a double holds |x| < {:.4g})",
                          printable(rec.token.substr(0, 40)), std::numeric_limits<double>::max());
  } else {
    problem = "not valid JSON: " + problem_of(rec.what);
  }
  const TextPosition pos = position_of(text, at > 0 ? at - 1 : 0);
  throw Error(fmt::format("{}: line {}, column {}: {}", where, pos.line, pos.column, problem));
}

json read_json_file(const std::string& path) {
  note_input(path);  // a configuration or manifest read here is never overwritten by an output
  const std::string text = read_text_file(path);
  check_memory(64.0 * static_cast<double>(text.size()), printable(path),
               "a JSON document takes up to ~64 bytes of memory per byte of text");
  return parse_json(text, path);
}

const char* json_type_name(const json& j) noexcept {
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  if (j.is_binary()) return "binary data";
  return "null";
}

}  // namespace sift::io
