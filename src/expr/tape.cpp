#include "expr/tape.h"

#include <algorithm>
#include <atomic>

#include "expr/expr.h"

namespace zs::expr {

TapeProgram::TapeProgram(std::vector<Instruction> code, uint32_t result, int degree,
                         std::string text)
    : code_(std::move(code)), result_(result), degree_(degree), text_(std::move(text)) {
  static std::atomic<uint64_t> next_id{1};
  id_ = next_id.fetch_add(1, std::memory_order_relaxed);
  for (const Instruction& in : code_) {
    switch (in.op) {
      case Op::POW:
      case Op::ATAN2: ++libm_calls_; break;
      default: break;
    }
    continuous_ = continuous_ && continuous_op(in);
  }
  // Per operand slot, its first SIN and its first COS (0: none; slots 0 … 2 are x, y, z, never
  // a SIN or COS), then the pairs among them.
  const size_t n = code_.size();
  std::vector<uint32_t> sin_of(n, 0), cos_of(n, 0);
  for (uint32_t i = 3; i < n; ++i) {
    const Instruction& in = code_[i];
    uint32_t* first = in.op == Op::SIN ? &sin_of[in.a] : in.op == Op::COS ? &cos_of[in.a] : nullptr;
    if (first && *first == 0) *first = i;
  }
  sincos_partners_.assign(n, 0);
  for (size_t a = 0; a < n; ++a)
    if (sin_of[a] != 0 && cos_of[a] != 0) {
      sincos_partners_[sin_of[a]] = cos_of[a];
      sincos_partners_[cos_of[a]] = sin_of[a];
    }
}

bool TapeProgram::continuous_op(const Instruction& in) const {
  switch (in.op) {
    case Op::DIV: return code_[in.b].op == Op::CONST;  // a pole where a varying divisor is 0
    case Op::POW_INT: return in.k >= 0;
    case Op::POW:    // x^y with y < 0 has a pole at x = 0
    case Op::TAN:    // poles at π/2 + kπ
    case Op::LOG:    // −∞ at 0
    case Op::ATAN2:  // jumps by 2π across its branch cut
    case Op::FLOOR:
    case Op::SIGN:
    case Op::MOD: return false;
    case Op::CONST: case Op::VAR_X: case Op::VAR_Y: case Op::VAR_Z: case Op::NEG: case Op::ADD:
    case Op::SUB: case Op::MUL: case Op::SQRT: case Op::ABS: case Op::SIN: case Op::COS:
    case Op::ASIN: case Op::ACOS: case Op::ATAN: case Op::EXP: case Op::MIN: case Op::MAX:
    case Op::LENGTH2: case Op::LENGTH3: case Op::CLAMP:
    case Op::SMIN: return true;  // min(a, b) as its smoothing k falls to 0
  }
  return false;
}

std::shared_ptr<const TapeProgram> TapeProgram::lower(const Graph& graph, NodeId root) {
  std::vector<bool> used(graph.size(), false);
  used[root] = true;
  for (size_t i = root + 1; i-- > 0;) {  // children have smaller ids than parents
    if (!used[i]) continue;
    const Node& node = graph[static_cast<NodeId>(i)];
    for (NodeId child : {node.a, node.b, node.c})
      if (child != no_node) used[child] = true;
  }
  used[graph.x()] = used[graph.y()] = used[graph.z()] = true;  // fixed slots 0, 1, 2

  std::vector<uint32_t> slot(graph.size(), 0);
  std::vector<Instruction> code;
  const NodeId last = std::max<NodeId>(root, graph.z());
  for (NodeId id = 0; id <= last; ++id) {
    if (!used[id]) continue;
    const Node& node = graph[id];
    Instruction in;
    in.op = node.op;
    in.a = node.a == no_node ? 0 : slot[node.a];
    in.b = node.b == no_node ? 0 : slot[node.b];
    in.c = node.c == no_node ? 0 : slot[node.c];
    in.k = node.k;
    slot[id] = static_cast<uint32_t>(code.size());
    code.push_back(in);
  }
  return std::make_shared<const TapeProgram>(std::move(code), slot[root], graph[root].degree,
                                             graph.to_string(root));
}

Tape::Tape(std::shared_ptr<const TapeProgram> program) : program_(std::move(program)) {}

size_t Tape::size() const { return program_ ? program_->code().size() : 0; }
bool Tape::is_polynomial() const { return degree() >= 0; }
bool Tape::is_continuous() const { return !program_ || program_->continuous(); }
int Tape::degree() const { return program_ ? program_->degree() : -1; }
std::string Tape::to_string() const { return program_ ? program_->text() : std::string(); }

}  // namespace zs::expr
