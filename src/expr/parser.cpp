#include "expr/parser.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <numbers>
#include <string_view>

#include "core/text.h"
#include "expr/tape.h"

namespace zs::expr {

const std::vector<std::pair<std::string, double>>& named_constants() {
  static const std::vector<std::pair<std::string, double>> constants = {
      {"pi", std::numbers::pi}, {"e", std::numbers::e}, {"phi", std::numbers::phi}};
  return constants;
}

namespace {

constexpr std::string_view variable_names[] = {"x", "y", "z"};

bool is_variable(std::string_view name) {
  for (std::string_view v : variable_names)
    if (v == name) return true;
  return false;
}

const double* find_constant(std::string_view name) {
  for (const auto& [constant, value] : named_constants())
    if (constant == name) return &value;
  return nullptr;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_name_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_name_char(char c) { return is_name_start(c) || is_digit(c); }
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

enum class Kind { number, name, symbol, end };

struct Token {
  Kind kind = Kind::end;
  size_t pos = 0;  ///< 0-based offset of the first character in the text
  size_t len = 0;
  double value = 0;  ///< for numbers
};

// Parentheses, calls and unary signs each count one level; far beyond any real equation, and it
// keeps a hostile "((((…" from overflowing the stack.
constexpr int max_depth = 256;
// The tree's height (a chain "a + b + c + …" is one level per operator): printing and lowering
// recurse over it, so it is bounded too, and the text's length with it (docs/scene-format.md).
constexpr int max_height = 1024;
constexpr size_t max_length = 65536;

class Parser {
 public:
  Parser(Graph& graph, const std::string& text, const SourceLoc& where, const Params& params)
      : graph_(graph), text_(text), where_(where), params_(params) {}

  NodeId parse_all() {
    if (text_.size() > max_length) {  // no excerpt: the line is too long to show
      const Position p = position_of(0);
      throw Error(SourceLoc{where_.file, p.line, p.column},
                  fmt::format("equation is {} characters long, above the limit of {}",
                              text_.size(), max_length));
    }
    advance();
    if (cur_.kind == Kind::end) fail_at(cur_.pos, "empty equation");
    const NodeId root = expr();
    if (cur_.kind != Kind::end) {
      if (is_symbol(cur_, ')')) fail_at(cur_.pos, "unexpected ')' with no matching '('");
      if (is_symbol(cur_, ',')) fail_at(cur_.pos, "unexpected ',' outside a function call");
      fail_at(cur_.pos, fmt::format("missing operator before {}", describe(cur_)));
    }
    return root;
  }

 private:
  /// Where the character at `offset` sits in the file. An equation may span lines (a TOML
  /// multi-line string): its first line starts at where_.column, later lines at column 1.
  /// Columns count code points, not bytes, as the TOML reader's do.
  struct Position {
    int line;
    int column;            ///< in the file
    size_t line_start;     ///< offset of the first character of the line in the text
    int column_in_line;    ///< 1-based, in the equation's line (for the caret)
  };

  Position position_of(size_t offset) const {
    Position p{where_.line, 0, 0, 1};
    for (size_t i = 0; i < offset && i < text_.size(); ++i) {
      if (text_[i] == '\n') {
        ++p.line;
        p.line_start = i + 1;
        p.column_in_line = 1;
      } else if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) {
        ++p.column_in_line;  // a UTF-8 continuation byte adds no column
      }
    }
    // An unknown column (0) is taken as 1, so offsets still land on the right character.
    const int base = where_.column > 0 ? where_.column : 1;
    p.column = p.line_start == 0 ? base + p.column_in_line - 1 : p.column_in_line;
    if (where_.line == 0) p.line = 0;
    return p;
  }

  [[noreturn]] void fail_at(size_t offset, const std::string& message) const {
    const Position p = position_of(offset);
    SourceLoc loc{where_.file, p.line, p.column};
    std::string line = text_.substr(p.line_start, text_.find('\n', p.line_start) - p.line_start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    throw Error(loc, message).with_excerpt(line, p.column_in_line);
  }

  int column_of(size_t offset) const { return position_of(offset).column; }

  std::string_view text_of(const Token& token) const {
    return std::string_view(text_).substr(token.pos, token.len);
  }

  static bool is_symbol_token(const Token& token) { return token.kind == Kind::symbol; }
  bool is_symbol(const Token& token, char c) const {
    return token.kind == Kind::symbol && text_[token.pos] == c;
  }
  static bool starts_expression(const Token& token, const std::string& text) {
    return token.kind == Kind::number || token.kind == Kind::name ||
           (token.kind == Kind::symbol && text[token.pos] == '(');
  }

  std::string describe(const Token& token) const {
    if (token.kind == Kind::end) return "end of equation";
    return fmt::format("'{}'", text_of(token));
  }

  // ---- lexer ----

  Token lex() {
    const size_t size = text_.size();
    while (pos_ < size && is_space(text_[pos_])) ++pos_;
    Token token;
    token.pos = pos_;
    if (pos_ >= size) {
      // Point just past the last token (not at trailing blanks): where the missing part belongs.
      token.pos = last_end_;
      token.kind = Kind::end;
      return token;
    }
    const char c = text_[pos_];
    if (is_digit(c) || c == '.') return lex_number();
    if (is_name_start(c)) {
      token.kind = Kind::name;
      while (pos_ < size && is_name_char(text_[pos_])) ++pos_;
    } else if (std::string_view("+-*/^(),").find(c) != std::string_view::npos) {
      token.kind = Kind::symbol;
      ++pos_;
    } else {
      // Show a whole UTF-8 sequence, not its first byte.
      size_t len = 1;
      const auto byte = static_cast<unsigned char>(c);
      if (byte >= 0xC0) {
        while (pos_ + len < size && (static_cast<unsigned char>(text_[pos_ + len]) & 0xC0) == 0x80)
          ++len;
      }
      fail_at(pos_, fmt::format("unexpected character '{}'", text_.substr(pos_, len)));
    }
    token.len = pos_ - token.pos;
    last_end_ = pos_;
    return token;
  }

  Token lex_number() {
    const size_t size = text_.size();
    Token token;
    token.kind = Kind::number;
    token.pos = pos_;
    size_t digits = 0;
    while (pos_ < size && is_digit(text_[pos_])) ++pos_, ++digits;
    if (pos_ < size && text_[pos_] == '.') {
      ++pos_;
      while (pos_ < size && is_digit(text_[pos_])) ++pos_, ++digits;
    }
    const auto so_far = [&] { return std::string_view(text_).substr(token.pos, pos_ - token.pos); };
    if (digits == 0) fail_at(token.pos, fmt::format("number '{}' has no digits", so_far()));
    if (pos_ < size && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < size && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (pos_ >= size || !is_digit(text_[pos_]))
        fail_at(token.pos, fmt::format("number '{}' has no exponent digits", so_far()));
      while (pos_ < size && is_digit(text_[pos_])) ++pos_;
    }
    token.len = pos_ - token.pos;
    const char* first = text_.data() + token.pos;
    const auto [end, ec] = std::from_chars(first, first + token.len, token.value);
    if (ec == std::errc::result_out_of_range)
      fail_at(token.pos, fmt::format("number '{}' is out of range", so_far()));
    if (ec != std::errc() || end != first + token.len)  // cannot happen for the pattern above
      fail_at(token.pos, fmt::format("malformed number '{}'", so_far()));
    last_end_ = pos_;
    return token;
  }

  void advance() {
    prev_ = cur_;
    cur_ = lex();
  }

  void enter(const Token& at) {
    if (++depth_ > max_depth)
      fail_at(at.pos, fmt::format("equation nests deeper than {} levels", max_depth));
  }
  void leave() { --depth_; }

  /// graph_.make, keeping the height of every node made (leaves are 1) below max_height; `at`
  /// is the operator or function token, where the error points.
  NodeId make(const Token& at, Op op, NodeId a, NodeId b = no_node, NodeId c = no_node) {
    int h = 0;
    for (NodeId child : {a, b, c})
      if (child != no_node && child < height_.size()) h = std::max(h, height_[child]);
    const NodeId id = graph_.make(op, a, b, c);
    if (++h > max_height)
      fail_at(at.pos, fmt::format("equation nests more than {} operations deep", max_height));
    if (id >= height_.size()) height_.resize(id + 1, 0);
    height_[id] = std::max(height_[id], h);
    return id;
  }

  // ---- grammar ----

  NodeId expr() {
    NodeId lhs = term();
    while (is_symbol(cur_, '+') || is_symbol(cur_, '-')) {
      const Op op = text_[cur_.pos] == '+' ? Op::ADD : Op::SUB;
      const Token at = cur_;
      advance();
      const NodeId rhs = term();
      lhs = make(at, op, lhs, rhs);
    }
    return lhs;
  }

  NodeId term() {
    NodeId lhs = unary();
    while (is_symbol(cur_, '*') || is_symbol(cur_, '/')) {
      const Op op = text_[cur_.pos] == '*' ? Op::MUL : Op::DIV;
      const Token at = cur_;
      advance();
      const NodeId rhs = unary();
      lhs = make(at, op, lhs, rhs);
    }
    return lhs;
  }

  NodeId unary() {
    if (is_symbol(cur_, '-') || is_symbol(cur_, '+')) {
      const Token sign = cur_;
      enter(sign);
      advance();
      const NodeId operand = unary();
      leave();
      return text_[sign.pos] == '-' ? make(sign, Op::NEG, operand) : operand;
    }
    return power();
  }

  NodeId power() {
    const NodeId base = primary();
    if (!is_symbol(cur_, '^')) return base;
    const Token at = cur_;
    enter(at);  // x^x^x^… recurses once per '^'
    advance();
    const NodeId exponent = unary();  // unary → power: right-associative
    leave();
    return make(at, Op::POW, base, exponent);
  }

  NodeId primary() {
    if (cur_.kind == Kind::number) {
      const double value = cur_.value;
      advance();
      return graph_.constant(value);
    }
    if (cur_.kind == Kind::name) {
      const Token name = cur_;
      advance();
      return is_symbol(cur_, '(') ? call(name) : name_ref(name);
    }
    if (is_symbol(cur_, '(')) {
      const Token open = cur_;
      enter(open);
      advance();
      const NodeId inner = expr();
      expect_close(open);
      leave();
      return inner;
    }
    fail_expected_expression();
  }

  [[noreturn]] void fail_expected_expression() const {
    std::string expected = "expected an expression";
    if (is_symbol_token(prev_) && prev_.len > 0)
      expected += fmt::format(" after '{}'", text_of(prev_));
    if (cur_.kind == Kind::end) fail_at(cur_.pos, "unexpected end of equation: " + expected);
    std::string message = fmt::format("{}, got {}", expected, describe(cur_));
    if (is_symbol(prev_, '*') && is_symbol(cur_, '*')) message += " (write powers as x^2)";
    fail_at(cur_.pos, message);
  }

  /// After the contents of '(' … : a ')' must follow.
  void expect_close(const Token& open) {
    if (is_symbol(cur_, ')')) {
      advance();
      return;
    }
    if (starts_expression(cur_, text_))
      fail_at(cur_.pos, fmt::format("missing operator before {}", describe(cur_)));
    fail_at(cur_.pos, fmt::format("expected ')' to close '(' at column {}, got {}",
                                  column_of(open.pos), describe(cur_)));
  }

  NodeId call(const Token& name_token) {
    const std::string name(text_of(name_token));
    const std::vector<Op> candidates = ops_called(name);
    if (candidates.empty()) {
      if (is_variable(name) || params_.count(name) || find_constant(name))
        fail_at(name_token.pos, fmt::format("'{}' is not a function", name));
      fail_at(name_token.pos,
              fmt::format("unknown function '{}'{}", name, did_you_mean(name, function_names())));
    }
    const Token open = cur_;
    enter(open);
    advance();
    std::vector<NodeId> args;
    if (!is_symbol(cur_, ')')) {
      args.push_back(expr());
      while (is_symbol(cur_, ',')) {
        advance();
        args.push_back(expr());
      }
    }
    expect_close(open);
    leave();

    for (Op op : candidates) {
      if (arity(op) != static_cast<int>(args.size())) continue;
      args.resize(3, no_node);
      return make(name_token, op, args[0], args[1], args[2]);
    }
    std::string arities;
    for (size_t i = 0; i < candidates.size(); ++i) {
      if (i > 0) arities += i + 1 == candidates.size() ? " or " : ", ";
      arities += std::to_string(arity(candidates[i]));
    }
    const bool plural = candidates.size() > 1 || arity(candidates[0]) != 1;
    fail_at(name_token.pos, fmt::format("{} takes {} argument{}, got {}", name, arities,
                                        plural ? "s" : "", args.size()));
  }

  NodeId name_ref(const Token& name_token) {
    const std::string name(text_of(name_token));
    if (name == "x") return graph_.x();
    if (name == "y") return graph_.y();
    if (name == "z") return graph_.z();
    if (auto it = params_.find(name); it != params_.end()) return graph_.constant(it->second);
    if (const double* value = find_constant(name)) return graph_.constant(*value);
    if (!ops_called(name).empty())
      fail_at(name_token.pos, fmt::format("'{}' is a function: call it as {}(...)", name, name));
    // Parameters first: on a tie, the user's own name is the likelier intended one.
    std::vector<std::string> known;
    for (const auto& [param, value] : params_) known.push_back(param);
    known.insert(known.end(), std::begin(variable_names), std::end(variable_names));
    for (const auto& [constant, value] : named_constants()) known.push_back(constant);
    fail_at(name_token.pos,
            fmt::format("unknown variable '{}'{}", name, did_you_mean(name, known)));
  }

  Graph& graph_;
  const std::string& text_;
  const SourceLoc& where_;
  const Params& params_;
  size_t pos_ = 0;
  size_t last_end_ = 0;
  Token cur_;
  Token prev_;
  int depth_ = 0;
  std::vector<int> height_;  ///< by NodeId; 0 = a leaf (or not made here)
};

}  // namespace

NodeId parse(Graph& graph, const std::string& text, const SourceLoc& where, const Params& params) {
  return Parser(graph, text, where, params).parse_all();
}

bool is_reserved_name(const std::string& name) {
  if (is_variable(name) || find_constant(name)) return true;
  return !ops_called(name).empty();
}

Tape compile(const std::string& text, const SourceLoc& where, const Params& params) {
  for (const auto& [name, value] : params) {
    if (!is_reserved_name(name)) continue;
    const char* what = is_variable(name)     ? "a variable"
                       : find_constant(name) ? "a constant"
                                             : "a function";
    throw Error(where, fmt::format("parameter name '{}' is reserved: it is {}", name, what));
  }
  Graph graph;
  const NodeId root = parse(graph, text, where, params);
  return Tape(TapeProgram::lower(graph, root));
}

}  // namespace zs::expr
