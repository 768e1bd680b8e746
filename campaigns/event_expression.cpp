#include "campaigns/event_expression.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace perilune::campaigns {

namespace {

enum class Tok { kNumber, kName, kString, kOp, kOpen, kClose, kEnd };

struct Token {
  Tok kind;
  std::string text;
  double number = 0.0;
  std::size_t pos = 0;
};

std::vector<Token> tokens_of(const std::string& s) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    if (c == '(' || c == ')') {
      out.push_back({c == '(' ? Tok::kOpen : Tok::kClose, std::string(1, c), 0.0, start});
      ++i;
    } else if (c == '<' || c == '>' || c == '=' || c == '!') {
      std::string op(1, c);
      if (i + 1 < s.size() && s[i + 1] == '=') op += '=';
      if (op == "=" || op == "!") throw EventError(start, "'" + op + "' is not an operator; expected ==, !=, <, <=, > or >=");
      out.push_back({Tok::kOp, op, 0.0, start});
      i += op.size();
    } else if (c == '\'' || c == '"') {
      const std::size_t end = s.find(c, i + 1);
      if (end == std::string::npos) throw EventError(start, "the quoted name is not closed");
      out.push_back({Tok::kString, s.substr(i + 1, end - i - 1), 0.0, start});
      i = end + 1;
    } else if (std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+') {
      char* stop = nullptr;
      const double v = std::strtod(s.c_str() + i, &stop);
      if (stop == s.c_str() + i) throw EventError(start, "expected a number");
      i = static_cast<std::size_t>(stop - s.c_str());
      out.push_back({Tok::kNumber, s.substr(start, i - start), v, start});
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_')) ++i;
      out.push_back({Tok::kName, s.substr(start, i - start), 0.0, start});
    } else {
      throw EventError(start, std::string("unexpected character '") + c + "'");
    }
  }
  out.push_back({Tok::kEnd, "", 0.0, s.size()});
  return out;
}

}  // namespace

struct EventExpression::Node {
  enum class Kind { kOr, kAnd, kNot, kCompare };
  enum class Operand { kNumber, kColumn, kStatus, kStatusName };
  Kind kind = Kind::kCompare;
  std::vector<std::shared_ptr<const Node>> children;
  // kCompare
  std::string op;
  Operand left = Operand::kNumber, right = Operand::kNumber;
  double left_value = 0.0, right_value = 0.0;        // numbers, or the status as a number
  std::size_t left_offset = 0, right_offset = 0;     // columns: offset in the row's values
};

namespace {

using Node = EventExpression::Node;

const std::vector<std::pair<std::string, io::SampleStatus>>& status_names() {
  static const std::vector<std::pair<std::string, io::SampleStatus>> names = {
      {"impact", io::SampleStatus::kImpact}, {"max_duration", io::SampleStatus::kMaxDuration}, {"failed", io::SampleStatus::kFailed}};
  return names;
}

class Parser {
 public:
  Parser(const std::string& text, const io::ResultSchema& schema) : t_(tokens_of(text)), schema_(schema) {}

  std::shared_ptr<const Node> parse() {
    auto e = expression();
    if (peek().kind != Tok::kEnd) throw EventError(peek().pos, "expected 'and', 'or' or the end, found '" + peek().text + "'");
    return e;
  }

 private:
  const Token& peek() const { return t_[i_]; }
  const Token& next() { return t_[i_++]; }
  bool keyword(const char* k) const { return peek().kind == Tok::kName && peek().text == k; }

  std::shared_ptr<const Node> expression() { return chain(Node::Kind::kOr, "or", &Parser::term); }
  std::shared_ptr<const Node> term() { return chain(Node::Kind::kAnd, "and", &Parser::factor); }

  // sub (word sub)*: one operand, or a node of `kind` over all of them.
  std::shared_ptr<const Node> chain(Node::Kind kind, const char* word, std::shared_ptr<const Node> (Parser::*sub)()) {
    auto first = (this->*sub)();
    if (!keyword(word)) return first;
    auto n = std::make_shared<Node>();
    n->kind = kind;
    n->children.push_back(first);
    while (keyword(word)) {
      next();
      n->children.push_back((this->*sub)());
    }
    return n;
  }

  std::shared_ptr<const Node> factor() {
    if (keyword("not")) {
      next();
      auto n = std::make_shared<Node>();
      n->kind = Node::Kind::kNot;
      n->children.push_back(factor());
      return n;
    }
    if (peek().kind == Tok::kOpen) {
      next();
      auto e = expression();
      if (peek().kind != Tok::kClose) throw EventError(peek().pos, "expected ')'");
      next();
      return e;
    }
    return comparison();
  }

  // One side of a comparison: its kind, value and offset.
  void operand(Node::Operand& kind, double& value, std::size_t& offset) {
    const Token& tk = next();
    if (tk.kind == Tok::kNumber) {
      kind = Node::Operand::kNumber;
      value = tk.number;
      return;
    }
    if (tk.kind == Tok::kString) {
      for (const auto& [name, st] : status_names())
        if (name == tk.text) {
          kind = Node::Operand::kStatusName;
          value = static_cast<double>(st);
          return;
        }
      throw EventError(tk.pos, "'" + tk.text + "' is not a status; expected 'impact', 'max_duration' or 'failed'");
    }
    if (tk.kind == Tok::kName && tk.text != "and" && tk.text != "or" && tk.text != "not") {
      if (tk.text == "status") {
        kind = Node::Operand::kStatus;
        return;
      }
      std::string valid = "status";
      for (const io::ResultColumn& c : schema_.columns) {
        if (c.width != 1 || c.group != "results") continue;
        valid += ", " + c.name;
        if (c.name == tk.text) {
          kind = Node::Operand::kColumn;
          offset = schema_.offset(c.name);
          return;
        }
      }
      throw EventError(tk.pos, "'" + tk.text + "' is not a result column of this campaign; valid: " + valid);
    }
    throw EventError(tk.pos, tk.kind == Tok::kEnd ? "expected a number, a column or a quoted status, found the end"
                                                  : "expected a number, a column or a quoted status, found '" + tk.text + "'");
  }

  std::shared_ptr<const Node> comparison() {
    auto n = std::make_shared<Node>();
    n->kind = Node::Kind::kCompare;
    const std::size_t start = peek().pos;
    operand(n->left, n->left_value, n->left_offset);
    if (peek().kind != Tok::kOp) throw EventError(peek().pos, "expected a comparison (<, <=, >, >=, ==, !=)");
    const Token& op = next();
    n->op = op.text;
    operand(n->right, n->right_value, n->right_offset);
    const bool status_left = n->left == Node::Operand::kStatus || n->left == Node::Operand::kStatusName;
    const bool status_right = n->right == Node::Operand::kStatus || n->right == Node::Operand::kStatusName;
    if (status_left != status_right) throw EventError(start, "status is compared with a quoted status name, e.g. status == 'impact'");
    if (status_left && n->op != "==" && n->op != "!=") throw EventError(op.pos, "status takes == or != only");
    return n;
  }

  std::vector<Token> t_;
  std::size_t i_ = 0;
  const io::ResultSchema& schema_;
};

double operand_value(Node::Operand kind, double value, std::size_t offset, const io::SampleRow& row) {
  switch (kind) {
    case Node::Operand::kNumber:
    case Node::Operand::kStatusName: return value;
    case Node::Operand::kColumn: return offset < row.values.size() ? row.values[offset] : std::nan("");
    case Node::Operand::kStatus: return static_cast<double>(row.status);
  }
  return std::nan("");
}

bool evaluate(const Node& n, const io::SampleRow& row) {
  switch (n.kind) {
    case Node::Kind::kOr:
      for (const auto& c : n.children)
        if (evaluate(*c, row)) return true;
      return false;
    case Node::Kind::kAnd:
      for (const auto& c : n.children)
        if (!evaluate(*c, row)) return false;
      return true;
    case Node::Kind::kNot: return !evaluate(*n.children[0], row);
    case Node::Kind::kCompare: {
      const double a = operand_value(n.left, n.left_value, n.left_offset, row);
      const double b = operand_value(n.right, n.right_value, n.right_offset, row);
      if (n.op == "<") return a < b;
      if (n.op == "<=") return a <= b;
      if (n.op == ">") return a > b;
      if (n.op == ">=") return a >= b;
      if (n.op == "==") return a == b;
      return !(a == b) && !std::isnan(a) && !std::isnan(b);  // "!=": false with NaN, as every comparison
    }
  }
  return false;
}

}  // namespace

EventExpression::EventExpression(const std::string& text, const io::ResultSchema& schema)
    : text_(text), root_(Parser(text, schema).parse()) {}

bool EventExpression::operator()(const io::SampleRow& row) const { return evaluate(*root_, row); }

}  // namespace perilune::campaigns
