// baselines/treegp/tree.cpp: program trees (see tree.h).
#include "baselines/treegp/tree.h"
#include "base/dmath.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace baselines::treegp {

int arity(Op op) {
  switch (op) {
    case Op::add: case Op::sub: case Op::mul: case Op::div: case Op::atg:
    case Op::adf0: case Op::adf1: case Op::adf2: case Op::adf3:
      return 2;
    case Op::ifltz:
      return 3;
    default:
      return 0;
  }
}

bool is_function(Op op) { return arity(op) > 0; }

double protected_div(double a, double b) { return b == 0.0 ? 1.0 : a / b; }
double atg(double a, double b) { return (a == 0.0 && b == 0.0) ? 0.0 : dmath::atan2(a, b); }
double ifltz(double a, double b, double c) { return a < 0.0 ? b : c; }

namespace {

// Evaluates the subtree at `pos` (advancing it past the subtree). `args` are
// an ADF's two arguments (unused in the RPB).
double eval(const Program& p, const Node* nodes, size_t& pos, std::span<const double> obs,
            const double* args) {
  const Node& n = nodes[pos++];
  switch (n.op) {
    case Op::x: return obs[0];
    case Op::y: return obs[1];
    case Op::theta_c: return obs[2];
    case Op::theta_s: return obs[3];
    case Op::constant: return n.value;
    case Op::arg0: return args[0];
    case Op::arg1: return args[1];
    case Op::ifltz: {
      // All three arguments are evaluated (the functions have no side
      // effects, so this equals Koza's lazy IFLTZ).
      double a = eval(p, nodes, pos, obs, args);
      double b = eval(p, nodes, pos, obs, args);
      double c = eval(p, nodes, pos, obs, args);
      return ifltz(a, b, c);
    }
    default: break;
  }
  double a = eval(p, nodes, pos, obs, args);
  double b = eval(p, nodes, pos, obs, args);
  switch (n.op) {
    case Op::add: return a + b;
    case Op::sub: return a - b;
    case Op::mul: return a * b;
    case Op::div: return protected_div(a, b);
    case Op::atg: return atg(a, b);
    default: {
      const double call[2] = {a, b};
      const Branch& f = p.adfs[static_cast<size_t>(static_cast<int>(n.op) - static_cast<int>(Op::adf0))];
      size_t q = 0;
      return eval(p, f.data(), q, obs, call);
    }
  }
}

// The terminals and functions a branch draws from.
struct Alphabet {
  std::vector<Op> terminals, functions;
};

Alphabet alphabet(const BranchSet& set) {
  Alphabet a;
  a.terminals = {Op::x, Op::y, Op::theta_c, Op::theta_s};
  if (set.constant) a.terminals.push_back(Op::constant);
  if (set.adf) {
    a.terminals.push_back(Op::arg0);
    a.terminals.push_back(Op::arg1);
  }
  a.functions = {Op::add, Op::sub, Op::mul, Op::div, Op::atg, Op::ifltz};
  if (!set.adf)
    for (int k = 0; k < set.adfs; ++k)
      a.functions.push_back(static_cast<Op>(static_cast<int>(Op::adf0) + k));
  return a;
}

Node terminal(const Alphabet& a, sbb::Rng& rng) {
  Node n{a.terminals[rng.below(static_cast<uint32_t>(a.terminals.size()))], 0.0};
  if (n.op == Op::constant) n.value = rng.uniform(-1.0, 1.0);  // Koza's R for the truck
  return n;
}

void build(const Alphabet& a, int depth, bool full, bool root, sbb::Rng& rng, Branch& out) {
  bool function;
  if (depth == 0) function = false;
  else if (full || root) function = true;
  else {
    // grow: uniform over the union of both sets
    const auto all = static_cast<uint32_t>(a.terminals.size() + a.functions.size());
    function = rng.below(all) >= a.terminals.size();
  }
  if (!function) {
    out.push_back(terminal(a, rng));
    return;
  }
  const Op op = a.functions[rng.below(static_cast<uint32_t>(a.functions.size()))];
  out.push_back({op, 0.0});
  for (int i = 0; i < arity(op); ++i) build(a, depth - 1, full, false, rng, out);
}

int depth_at(const Branch& b, size_t& pos) {
  const int n = arity(b[pos++].op);
  int d = 0;
  for (int i = 0; i < n; ++i) d = std::max(d, 1 + depth_at(b, pos));
  return d;
}

// A crossover point of `b`: internal with probability `internal` when there
// is a function node, else a terminal.
size_t pick_point(const Branch& b, double internal, sbb::Rng& rng) {
  size_t functions = 0;
  for (const Node& n : b) functions += is_function(n.op) ? 1 : 0;
  const size_t terminals = b.size() - functions;
  const bool want_function = functions > 0 && rng.chance(internal);
  size_t k = rng.below(static_cast<uint32_t>(want_function ? functions : terminals));
  for (size_t i = 0; i < b.size(); ++i)
    if (is_function(b[i].op) == want_function && k-- == 0) return i;
  return 0;
}

// Printed names, by Op (the constant prints its value).
constexpr const char* kNames[] = {"+", "-", "*", "%", "ATG", "IFLTZ", "x", "y", "theta_c",
                                  "theta_s", "", "ARG0", "ARG1", "ADF0", "ADF1", "ADF2", "ADF3"};
constexpr int kNumOps = 17;

void print(const Branch& b, size_t& pos, std::string& out) {
  const auto& names = kNames;
  const Node& n = b[pos++];
  if (n.op == Op::constant) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", n.value);
    out += buf;
    return;
  }
  if (!is_function(n.op)) {
    out += names[static_cast<int>(n.op)];
    return;
  }
  out += "(";
  out += names[static_cast<int>(n.op)];
  for (int i = 0; i < arity(n.op); ++i) {
    out += " ";
    print(b, pos, out);
  }
  out += ")";
}

bool valid_branch(const Branch& b, const BranchSet& set) {
  if (b.empty()) return false;
  int open = 1;  // arguments still expected
  for (size_t i = 0; i < b.size(); ++i) {
    if (open == 0) return false;  // nodes after the tree closed
    const Op op = b[i].op;
    const int k = static_cast<int>(op);
    if (k > static_cast<int>(Op::adf3)) return false;
    if ((op == Op::arg0 || op == Op::arg1) && !set.adf) return false;
    if (k >= static_cast<int>(Op::adf0) && (set.adf || k - static_cast<int>(Op::adf0) >= set.adfs))
      return false;
    open += arity(op) - 1;
  }
  return open == 0;
}

// Reads one subtree of prefix text at `pos` into `out`.
void parse_subtree(const std::string& t, size_t& pos, Branch& out) {
  auto skip = [&] { while (pos < t.size() && t[pos] == ' ') ++pos; };
  auto word = [&] {
    skip();
    size_t start = pos;
    while (pos < t.size() && t[pos] != ' ' && t[pos] != '(' && t[pos] != ')') ++pos;
    return t.substr(start, pos - start);
  };
  auto bad = [&](const std::string& what) {
    throw std::invalid_argument("tree text: " + what + " at column " + std::to_string(pos + 1) +
                                " of \"" + t + "\"");
  };
  skip();
  if (pos >= t.size()) bad("expected a node");
  const bool open = t[pos] == '(';
  if (open) ++pos;
  const std::string w = word();
  if (w.empty()) bad("expected a name or a number");
  int op = -1;
  for (int k = 0; k < kNumOps; ++k)
    if (k != static_cast<int>(Op::constant) && w == kNames[k]) op = k;
  if (op < 0) {
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (end != w.c_str() + w.size()) bad("unknown name \"" + w + "\"");
    if (open) bad("a constant takes no arguments");
    out.push_back({Op::constant, v});
    return;
  }
  const Op o = static_cast<Op>(op);
  if (open != is_function(o)) bad(open ? "a terminal in parentheses" : "a function without arguments");
  out.push_back({o, 0.0});
  for (int i = 0; i < arity(o); ++i) parse_subtree(t, pos, out);
  if (open) {
    skip();
    if (pos >= t.size() || t[pos] != ')') bad("expected )");
    ++pos;
  }
}

Branch parse_branch(const std::string& text) {
  Branch b;
  size_t pos = 0;
  parse_subtree(text, pos, b);
  while (pos < text.size() && text[pos] == ' ') ++pos;
  if (pos != text.size())
    throw std::invalid_argument("tree text: trailing text after the tree: \"" + text + "\"");
  return b;
}

}  // namespace

Program parse_program(const std::string& text) {
  Program p;
  std::istringstream in(text);
  bool rpb = false;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    const std::string adf_head = "ADF" + std::to_string(p.adfs.size()) + "(ARG0, ARG1): ";
    if (!rpb && line.rfind(adf_head, 0) == 0) {
      p.adfs.push_back(parse_branch(line.substr(adf_head.size())));
    } else if (!rpb && line.rfind("RPB: ", 0) == 0) {
      p.rpb = parse_branch(line.substr(5));
      rpb = true;
    } else {
      throw std::invalid_argument("tree text: expected \"" + adf_head + "...\" or \"RPB: ...\", got \"" +
                                  line + "\"");
    }
  }
  if (!rpb) throw std::invalid_argument("tree text: no RPB line");
  if (!valid(p)) throw std::invalid_argument("tree text: not a valid program");
  return p;
}

double evaluate(const Program& p, std::span<const double> obs) {
  size_t pos = 0;
  return eval(p, p.rpb.data(), pos, obs, nullptr);
}

size_t subtree_end(const Branch& b, size_t i) {
  int open = 1;
  while (open > 0) open += arity(b[i++].op) - 1;
  return i;
}

int depth(const Branch& b) {
  size_t pos = 0;
  return depth_at(b, pos);
}

bool valid(const Program& p) {
  if (p.adfs.size() > static_cast<size_t>(kMaxAdfs)) return false;
  if (!valid_branch(p.rpb, {false, static_cast<int>(p.adfs.size())})) return false;
  for (const Branch& f : p.adfs)
    if (!valid_branch(f, {true, 0})) return false;
  return true;
}

Branch make_full(const BranchSet& set, int depth, sbb::Rng& rng) {
  Branch b;
  build(alphabet(set), depth, true, true, rng, b);
  return b;
}

Branch make_grow(const BranchSet& set, int depth, sbb::Rng& rng) {
  Branch b;
  build(alphabet(set), depth, false, true, rng, b);
  return b;
}

Program make_ramped(int index, int adfs, int min_depth, int max_depth, bool constant,
                    sbb::Rng& rng) {
  const int levels = max_depth - min_depth + 1;
  const int d = min_depth + index % levels;
  const bool full = (index / levels) % 2 == 0;
  Program p;
  const BranchSet adf{true, 0, constant}, rpb{false, adfs, constant};
  for (int k = 0; k < adfs; ++k) p.adfs.push_back(full ? make_full(adf, d, rng) : make_grow(adf, d, rng));
  p.rpb = full ? make_full(rpb, d, rng) : make_grow(rpb, d, rng);
  return p;
}

Program crossover(const Program& a, const Program& b, double internal, int max_depth,
                  sbb::Rng& rng) {
  // The branch: a point drawn uniformly over all of a's nodes decides it,
  // i.e. a branch with probability proportional to its size.
  size_t total = a.rpb.size();
  for (const Branch& f : a.adfs) total += f.size();
  size_t k = rng.below(static_cast<uint32_t>(total));
  int branch = -1;  // -1 = RPB
  if (k >= a.rpb.size()) {
    k -= a.rpb.size();
    for (size_t f = 0; f < a.adfs.size(); ++f) {
      if (k < a.adfs[f].size()) {
        branch = static_cast<int>(f);
        break;
      }
      k -= a.adfs[f].size();
    }
  }
  const Branch& ba = branch < 0 ? a.rpb : a.adfs[static_cast<size_t>(branch)];
  const Branch& bb = branch < 0 ? b.rpb : b.adfs[static_cast<size_t>(branch)];
  const size_t i = pick_point(ba, internal, rng);
  const size_t j = pick_point(bb, internal, rng);
  Branch child;
  child.reserve(ba.size() + bb.size());
  child.insert(child.end(), ba.begin(), ba.begin() + static_cast<std::ptrdiff_t>(i));
  child.insert(child.end(), bb.begin() + static_cast<std::ptrdiff_t>(j),
               bb.begin() + static_cast<std::ptrdiff_t>(subtree_end(bb, j)));
  child.insert(child.end(), ba.begin() + static_cast<std::ptrdiff_t>(subtree_end(ba, i)), ba.end());
  Program c = a;
  if (depth(child) > max_depth) return c;
  (branch < 0 ? c.rpb : c.adfs[static_cast<size_t>(branch)]) = std::move(child);
  return c;
}

std::string to_string(const Program& p) {
  std::string out;
  for (size_t f = 0; f < p.adfs.size(); ++f) {
    out += "ADF" + std::to_string(f) + "(ARG0, ARG1): ";
    size_t pos = 0;
    print(p.adfs[f], pos, out);
    out += "\n";
  }
  out += "RPB: ";
  size_t pos = 0;
  print(p.rpb, pos, out);
  return out;
}

}  // namespace baselines::treegp
