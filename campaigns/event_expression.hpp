#pragma once
// Named events: predicates on a sample's result row, written in a small expression language,
//
//   expression := term ("or" term)*
//   term       := factor ("and" factor)*
//   factor     := "not" factor | "(" expression ")" | comparison
//   comparison := operand ("<" | "<=" | ">" | ">=" | "==" | "!=") operand
//   operand    := number | column | 'status name'
//
// where a column is one of the kind's one-value result columns (/results) or `status`, compared
// with a status name in quotes ('impact', 'max_duration', 'failed'). A comparison with NaN is
// false (so "not (x < 1)" holds for a NaN x). Parsed against a results schema; an error says
// the position (0-based character) and what was expected. Evaluated on stored rows, so an event
// can be asked of any existing file (`perilune summary --event`).
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/result_schema.hpp"
#include "io/sample_row.hpp"

namespace perilune::campaigns {

class EventError : public std::runtime_error {
 public:
  EventError(std::size_t position, const std::string& what)
      : std::runtime_error("position " + std::to_string(position) + ": " + what), position_(position) {}
  std::size_t position() const { return position_; }

 private:
  std::size_t position_;
};

class EventExpression {
 public:
  // Throws EventError when `text` does not parse or names an unknown column or status.
  EventExpression(const std::string& text, const io::ResultSchema& schema);
  bool operator()(const io::SampleRow& row) const;
  const std::string& text() const { return text_; }

  struct Node;

 private:
  std::string text_;
  std::shared_ptr<const Node> root_;
};

// A campaign's [events]: its name (a /statistics dataset prefix) and its predicate.
struct NamedEvent {
  std::string name;
  EventExpression expression;
};

}  // namespace perilune::campaigns
