#include "expr/tape.h"

#include <algorithm>
#include <atomic>
#include <unordered_map>
#include <utility>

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
  // The first SIN and the first COS of each operand slot, then the pairs among them.
  sincos_partners_.assign(code_.size(), 0);
  std::unordered_map<uint32_t, std::pair<uint32_t, uint32_t>> trig;  // operand → (sin, cos)
  for (uint32_t i = 3; i < code_.size(); ++i) {
    const Instruction& in = code_[i];
    if (in.op != Op::SIN && in.op != Op::COS) continue;
    auto& [sin, cos] = trig[in.a];
    uint32_t& own = in.op == Op::SIN ? sin : cos;
    if (own == 0) own = i;
  }
  for (const auto& [operand, pair] : trig)
    if (pair.first != 0 && pair.second != 0) {
      sincos_partners_[pair.first] = pair.second;
      sincos_partners_[pair.second] = pair.first;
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
