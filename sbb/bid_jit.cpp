// sbb/bid_jit.cpp: compiling bidding programs to x86-64 (SSE2) with xbyak.
// A host function (System V ABI: rdi = state, rsi = best, returns the
// winner) keeps the state in rbx, best's address in r12 and the winner in
// r13, loads xmm14 = |.| mask and xmm15 = DBL_MAX, and calls its members'
// program subroutines in order. A program subroutine keeps register r in
// xmm r (r < 12), uses xmm12, xmm13 as scratch, returns the bid in xmm0;
// around a libm call it saves the live registers in 12 stack slots and
// reloads xmm14, xmm15 (calls may clobber every xmm register).
// Each instruction is the interpreter's (execute_in) in the same order:
//   two-argument op:  x = x op s;  x = (|x| <= DBL_MAX) ? x : +0  (a branch
//                     to a cold stub that zeroes x)
//   cond_negate:      x = (x < s) ? -x : x   (x finite: no check needed)
//   cos, log, exp:    x = f(s) through bid_cos/bid_log/bid_exp, then checked
// and after each member the winner test of PolicyGraph::decide:
//   if (b > best) { best = b; winner = k; }
// Before any code is made, constant folding (fold_constants below) drops
// the instructions whose inputs are all still constants (registers start
// at +0) and loads a constant into its register only where it is read.
// A cos, log or exp of a state variable is no call in the program: the
// host computes each one its members use once, into a table on its stack
// (r14), and the program reads it (state_functions below).
//
// A 4-lane block (AVX) does the same on 4 states at once: register r in
// ymm r, the state variable j at [rbx + 32 j] (kLanes values), the finite
// test's lanes in a mask (vcmppd), cos/log/exp through
// base/dmath.h's AVX entries (all 16 ymm registers caller-saved: the live
// ones are saved in a 12 x 32-byte frame), and the winner test as blends
// per lane. Its constants (|.| mask, DBL_MAX, -inf) sit at the block's start.
//
// An 8-lane block (AVX-512F) is the 4-lane one on zmm registers, with the
// state variable j at [rbx + 64 j], the tests' masks in k1, the sign bit for cond_negate in zmm16, and cos/log/exp
// through base/dmath.h's AVX-512 entries (a 12 x 64-byte frame). In both,
// the finite test branches to a cold stub as in the 1-lane code.
#include "sbb/bid_jit.h"

#include <algorithm>
#include <bit>
#include <limits>

#include "base/dmath.h"
#include <stdexcept>
#include <vector>

#ifdef SBB_HAVE_JIT
#include <sys/mman.h>
#include <xbyak/xbyak.h>
#endif

namespace sbb::jit {

#ifdef SBB_HAVE_JIT

bool available() { return true; }
bool lanes_available() { return dmath::has_avx(); }
bool wide_available() { return dmath::has_avx512(); }

namespace {

constexpr uint64_t kAbsMask = 0x7fffffffffffffffULL;
const uint64_t kMaxFinite = std::bit_cast<uint64_t>(std::numeric_limits<double>::max());
const uint64_t kMinusInf = std::bit_cast<uint64_t>(-std::numeric_limits<double>::infinity());
// A subroutine's stack frame: 12 save slots, and rsp 16-aligned at its libm
// calls (entered with rsp = 8 mod 16).
constexpr int kFrameBytes = 8 * kMaxRegisters + 8;
// The same for 4 and 8 lanes: 12 slots of 32 or 64 bytes (unaligned moves).
constexpr int kFrameBytes4 = 32 * kMaxRegisters + 8;
constexpr int kFrameBytes8 = 64 * kMaxRegisters + 8;

// ---- Constant folding (the same bits as the interpreter) ----
// Registers start at +0 for every bid, so an instruction whose inputs are
// all still compile-time constants has a constant result: sbb::apply, the
// interpreter's own rule, computes it here and no code is made for it. A
// register's constant is loaded (a kLoad step) only where an instruction or
// the bid (R0) reads it. Evolved truck programs fold about 9 % of their
// effective instructions and 15 % of their cos/log/exp calls (every
// symbiont at the end of each style's thesis-scale seed 1).
constexpr uint8_t kLoad = 0xff;  // step: register dst <- values[k]; reads nothing

struct Plan {
  std::vector<Instruction> steps;  // the instructions left, and kLoad steps
  std::vector<double> values;      // per step: a kLoad's constant
};

Plan fold_constants(std::span<const Instruction> code, int registers) {
  Plan p;
  double value[kMaxRegisters] = {};  // a register's value while known
  bool known[kMaxRegisters], in_reg[kMaxRegisters];
  std::fill_n(known, kMaxRegisters, true);
  std::fill_n(in_reg, kMaxRegisters, false);
  auto load = [&](int r) {
    if (!known[r] || in_reg[r]) return;
    p.steps.push_back({kLoad, 0, static_cast<uint8_t>(r), 0});
    p.values.push_back(value[r]);
    in_reg[r] = true;
  };
  for (const Instruction& in : code) {
    const Op op = static_cast<Op>(in.op);
    const bool src_reg = in.src < registers;
    if (src_reg && known[in.src] && (is_unary(op) || known[in.dst])) {
      value[in.dst] = apply(op, value[in.dst], value[in.src]);
      known[in.dst] = true;
      in_reg[in.dst] = false;
      continue;
    }
    if (!is_unary(op)) load(in.dst);
    if (src_reg) load(in.src);
    p.steps.push_back(in);
    p.values.push_back(0.0);
    known[in.dst] = false;
    in_reg[in.dst] = true;
  }
  load(0);
  return p;
}

// Registers live after each step (bit r: read by a later step or as the
// bid before it is written again): only these are kept across a call.
std::vector<uint32_t> live_after(std::span<const Instruction> steps, int registers) {
  std::vector<uint32_t> out(steps.size());
  uint32_t live = 1u;  // the bid is R0
  for (size_t k = steps.size(); k-- > 0;) {
    const Instruction& in = steps[k];
    out[k] = live;
    if (in.op == kLoad || is_unary(static_cast<Op>(in.op)))
      live &= ~(1u << in.dst);
    else
      live |= 1u << in.dst;  // a two-argument op reads its destination
    if (in.op != kLoad && in.src < registers) live |= 1u << in.src;
  }
  return out;
}

// ---- The state's functions, once per host ----
// A cos, log or exp of state variable j reads slot f * kMaxStateDim + j of
// a table that the host fills once per call, each value as the program
// would compute it (the call, then finite-or-zero), so that members sharing
// cos(s_j) make one call between them: about a quarter of the calls left
// after folding (truck, thesis scale, seed 1, counted over each host's
// members).
constexpr int kSlots = 3 * kMaxStateDim;
static_assert(kSlots <= 64, "a host's slots are one 64-bit mask");
// A host's table on its stack, and the padding that keeps rsp 16-aligned
// at its calls after its four pushes (kSlots * 8 is a multiple of 16).
constexpr int kTableBytes = 8 * kSlots + 8;
constexpr int kTableBytes4 = 32 * kSlots + 8;
constexpr int kTableBytes8 = 64 * kSlots + 8;

bool reads_slot(const Instruction& in, int registers) {
  return in.op != kLoad && is_unary(static_cast<Op>(in.op)) && in.src >= registers;
}
int slot_of(const Instruction& in, int registers) {
  const int f = in.op == static_cast<uint8_t>(Op::cos) ? 0 : in.op == static_cast<uint8_t>(Op::log) ? 1 : 2;
  return f * kMaxStateDim + (in.src - registers);
}
uint64_t slots_read(std::span<const Instruction> code, int registers) {
  uint64_t slots = 0;
  for (const Instruction& in : code)
    if (reads_slot(in, registers)) slots |= uint64_t{1} << slot_of(in, registers);
  return slots;
}

// Whether a program calls a function itself (cos, log, exp of a register).
bool has_calls(std::span<const Instruction> steps, int registers) {
  for (const Instruction& in : steps)
    if (in.op != kLoad && is_unary(static_cast<Op>(in.op)) && in.src < registers) return true;
  return false;
}
constexpr uint64_t kSignBit = 0x8000000000000000ULL;

}  // namespace

// The block's memory: one mapping of the bound size (program_bytes(),
// host_bytes()), pages touched only as code is written, owned by the
// block (xbyak's default allocator is a process-wide table, unguarded,
// shared by every thread that builds a graph).
class BlockMemory : public Xbyak::Allocator {
 public:
  uint8_t* alloc(size_t size) override {
    const size_t page = 4096;
    size_ = (size + page - 1) / page * page;
    void* p = mmap(nullptr, size_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS,
                   -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    return static_cast<uint8_t*>(p);
  }
  void free(uint8_t* p) override {
    if (p) munmap(p, size_);
  }
  bool useProtect() const override { return true; }

 private:
  size_t size_ = 0;
};

struct BlockMemoryHolder {
  BlockMemory memory;
};

struct CodeBlock::Impl : BlockMemoryHolder, Xbyak::CodeGenerator {
  using Xmm = Xbyak::Xmm;
  using Ymm = Xbyak::Ymm;
  using Zmm = Xbyak::Zmm;
  int registers;
  int lanes;
  Xbyak::Label abs_mask, max_finite, minus_inf, sign_bit;  // lanes blocks' constants
  std::vector<size_t> programs;  // each program's entry, from the block start
  std::vector<size_t> offsets;   // each host's entry, from the block start
  std::vector<uint64_t> program_slots;  // each program's slots (slots_read)
  bool finished = false;

  // One buffer of the final size (no growing, no copying), writable while
  // the code is made and executable afterwards.
  Impl(int r, size_t max_bytes, int n)
      : Xbyak::CodeGenerator(max_bytes, Xbyak::DontSetProtectRWE, &memory), registers(r), lanes(n) {
    if (lanes > 1) {
      L(abs_mask);
      dq(kAbsMask);
      L(max_finite);
      dq(kMaxFinite);
      L(minus_inf);
      dq(kMinusInf);
      L(sign_bit);
      dq(kSignBit);
    }
  }

  Xmm reg(int r) const { return Xmm(r); }

  void constants() {
    mov(rax, kAbsMask);
    movq(xmm14, rax);
    mov(rax, kMaxFinite);
    movq(xmm15, rax);
  }

  // v = (|v| <= DBL_MAX) ? v : +0, as finite_or_zero() in program.cpp. The
  // test is a branch, almost never taken, so that it stays off the chain of
  // dependent operations: "jb" is taken iff DBL_MAX < |v| or unordered (NaN),
  // to a stub after the program's code that zeroes v and jumps back.
  struct Stub {
    Xbyak::Label to;    // the stub
    Xbyak::Label back;  // the main path after the jb
    int reg;            // the register to zero
    int lanes = 1;      // 4: ymm13 holds the lanes to zero; 8: k1 does
  };
  std::vector<Stub> stubs_;  // of the current program
  // The current program's constants, after its code and stubs.
  struct Pooled {
    Xbyak::Label at;
    uint64_t bits;
  };
  std::vector<Pooled> pool_;

  // Register r (of `width` lanes) <- v in every lane.
  void load_constant(int r, double v, int width) {
    const uint64_t bits = std::bit_cast<uint64_t>(v);
    if (bits == 0) {  // +0 (not -0)
      if (width == kWideLanes) vpxorq(Zmm(r), Zmm(r), Zmm(r));
      else if (width == kLanes) vxorpd(Ymm(r), Ymm(r), Ymm(r));
      else xorpd(reg(r), reg(r));
      return;
    }
    Pooled& c = pool_.emplace_back();
    c.bits = bits;
    if (width == kWideLanes) vbroadcastsd(Zmm(r), ptr[rip + c.at]);
    else if (width == kLanes) vbroadcastsd(Ymm(r), ptr[rip + c.at]);
    else movsd(reg(r), ptr[rip + c.at]);
  }

  // Before a program: the plan, room for its labels (none is ever copied:
  // at most one stub and one constant a step), and whether it calls.
  Plan begin_program(std::span<const Instruction> code) {
    Plan plan = fold_constants(code, registers);
    stubs_.reserve(plan.steps.size());
    pool_.reserve(plan.steps.size());
    return plan;
  }

  void finite_or_zero(const Xmm& v) {
    movapd(xmm13, v);
    andpd(xmm13, xmm14);
    ucomisd(xmm15, xmm13);
    branch_to_stub(v.getIdx(), 1);
  }

  // The branch to a new stub for register `reg` (jb after the 1-lane
  // ucomisd, jnz after the lanes' test), and the main path's return label.
  void branch_to_stub(int reg, int lanes) {
    Stub& s = stubs_.emplace_back();
    s.reg = reg;
    s.lanes = lanes;
    if (lanes == 1)
      jb(s.to, T_NEAR);
    else
      jnz(s.to, T_NEAR);
    L(s.back);
  }

  // The cold stubs of the current program: v = +0, back to the main path.
  void stubs() {
    for (Stub& s : stubs_) {
      L(s.to);
      if (s.lanes == kWideLanes)
        vpxorq(Zmm(s.reg) | k1, Zmm(s.reg), Zmm(s.reg));
      else if (s.lanes == kLanes)
        vandnpd(Ymm(s.reg), ymm13, Ymm(s.reg));
      else
        xorpd(reg(s.reg), reg(s.reg));
      jmp(s.back, T_NEAR);
    }
    stubs_.clear();
    for (Pooled& c : pool_) {
      L(c.at);
      dq(c.bits);
    }
    pool_.clear();
  }

  // A call of program p, whose code is already in this block.
  void call_program(int32_t p) { call(getCode() + programs[static_cast<size_t>(p)]); }

  // The function of a cos, log or exp op: 1 lane, bid_cos and friends; 4
  // and 8 lanes, base/dmath.h's machine-code entries.
  static double (*function(uint8_t op))(double) {
    return op == static_cast<uint8_t>(Op::cos) ? bid_cos : op == static_cast<uint8_t>(Op::log) ? bid_log : bid_exp;
  }
  static const void* entry(uint8_t op, int width) {
    if (width == kWideLanes)
      return op == static_cast<uint8_t>(Op::cos)   ? dmath::cos35_avx512_entry()
             : op == static_cast<uint8_t>(Op::log) ? dmath::log35_avx512_entry()
                                                   : dmath::exp_avx512_entry();
    return op == static_cast<uint8_t>(Op::cos)   ? dmath::cos35_avx_entry()
           : op == static_cast<uint8_t>(Op::log) ? dmath::log35_avx_entry()
                                                 : dmath::exp_avx_entry();
  }

  // Before an 8-lane log: an ordinary load of the constant that SLEEF's
  // log broadcasts under a mask, so that its page's TLB entry is warm
  // (dmath::log35_avx512_masked_constant: a cold one cost ~100 cycles a call).
  void touch_log_constant() {
    if (const void* c = dmath::log35_avx512_masked_constant()) {
      mov(rax, reinterpret_cast<uint64_t>(c));
      mov(rax, qword[rax]);
    }
  }

  // A host's prologue: its members' slots of the state's functions into the
  // table at r14 (constants loaded; each call as a program makes it, then
  // the constants again and the finite test).
  void state_functions(uint64_t slots, int width) {
    stubs_.reserve(kSlots);
    constexpr Op kOps[3] = {Op::cos, Op::log, Op::exp};
    for (int slot = 0; slot < kSlots; ++slot) {
      if (!(slots >> slot & 1)) continue;
      const uint8_t op = static_cast<uint8_t>(kOps[slot / kMaxStateDim]);
      const int j = slot % kMaxStateDim;
      const bool log = op == static_cast<uint8_t>(Op::log);
      if (width == kWideLanes) {
        vmovupd(zmm0, zword[rbx + 64 * j]);
        if (log) {
          vpandq(zmm0, zmm0, zmm14);  // ln|s|
          touch_log_constant();
        }
        mov(rax, reinterpret_cast<uint64_t>(entry(op, width)));
        call(rax);
        constants8();
        finite_or_zero8(zmm0);
        vmovupd(zword[r14 + 64 * slot], zmm0);
      } else if (width == kLanes) {
        vmovupd(ymm0, yword[rbx + 32 * j]);
        if (log) vandpd(ymm0, ymm0, ymm14);
        mov(rax, reinterpret_cast<uint64_t>(entry(op, width)));
        call(rax);
        constants4();
        finite_or_zero4(ymm0);
        vmovupd(yword[r14 + 32 * slot], ymm0);
      } else {
        movsd(xmm0, qword[rbx + 8 * j]);
        mov(rax, reinterpret_cast<uint64_t>(function(op)));
        call(rax);
        constants();
        finite_or_zero(xmm0);
        movsd(qword[r14 + 8 * slot], xmm0);
      }
    }
  }

  void host(std::span<const int32_t> members, uint64_t slots) {
    push(rbx);
    push(r12);
    push(r13);
    push(r14);
    sub(rsp, kTableBytes);  // rsp = 0 mod 16 from here: each call enters at 8 mod 16
    mov(r14, rsp);
    mov(rbx, rdi);
    mov(r12, rsi);
    xor_(r13d, r13d);
    mov(rax, kMinusInf);
    mov(qword[r12], rax);
    constants();
    state_functions(slots, 1);
    for (size_t k = 0; k < members.size(); ++k) {
      call_program(members[k]);
      // The winner test on b = xmm0: "above" is b > best, false when
      // unordered; maxsd keeps best unless b > best.
      mov(eax, static_cast<uint32_t>(k));
      ucomisd(xmm0, qword[r12]);
      cmova(r13d, eax);
      maxsd(xmm0, qword[r12]);
      movsd(qword[r12], xmm0);
    }
    mov(eax, r13d);
    add(rsp, kTableBytes);
    pop(r14);
    pop(r13);
    pop(r12);
    pop(rbx);
    ret();
    stubs();
  }

  void program(std::span<const Instruction> resolved) {
    const Plan plan = begin_program(resolved);
    const std::span<const Instruction> code = plan.steps;
    const bool calls = has_calls(code, registers);
    if (calls) sub(rsp, kFrameBytes);
    const std::vector<uint32_t> live = live_after(code, registers);
    for (size_t k = 0; k < code.size(); ++k) {
      const Instruction& in = code[k];
      if (in.op == kLoad) {
        load_constant(in.dst, plan.values[k], 1);
        continue;
      }
      const Xmm x = reg(in.dst);
      const bool src_reg = in.src < registers;
      // The source: a program register or the state variable src - registers.
      const Xmm src_xmm = reg(src_reg ? in.src : 0);
      const Xbyak::Address src_mem = qword[rbx + 8 * (src_reg ? 0 : in.src - registers)];
      const Xbyak::Operand& src = src_reg ? static_cast<const Xbyak::Operand&>(src_xmm)
                                          : static_cast<const Xbyak::Operand&>(src_mem);
      switch (static_cast<Op>(in.op)) {
        case Op::add: addsd(x, src); finite_or_zero(x); break;
        case Op::sub: subsd(x, src); finite_or_zero(x); break;
        case Op::mul: mulsd(x, src); finite_or_zero(x); break;
        case Op::div: divsd(x, src); finite_or_zero(x); break;
        case Op::cond_negate:
          // mask = (x < s); x ^= mask & sign bit, the sign bit being ~|.|mask.
          movapd(xmm13, x);
          cmpltsd(xmm13, src);
          movapd(xmm12, xmm14);
          andnpd(xmm12, xmm13);
          xorpd(x, xmm12);
          break;
        case Op::cos:
        case Op::log:
        case Op::exp: {
          if (!src_reg) {  // the host's table holds f(s_j)
            movsd(x, qword[r14 + 8 * slot_of(in, registers)]);
            break;
          }
          double (*f)(double) = function(in.op);
          const uint32_t save = live[k] & ~(1u << in.dst);
          for (int r = 0; r < registers; ++r)
            if (save & (1u << r)) movsd(qword[rsp + 8 * r], reg(r));
          if (in.src != 0) movapd(xmm0, reg(in.src));
          mov(rax, reinterpret_cast<uint64_t>(f));
          call(rax);
          movapd(xmm12, xmm0);
          constants();
          for (int r = 0; r < registers; ++r)
            if (save & (1u << r)) movsd(reg(r), qword[rsp + 8 * r]);
          finite_or_zero(xmm12);
          movapd(x, xmm12);
          break;
        }
        default:
          throw std::logic_error("bid_jit: unresolved op " + std::to_string(in.op));
      }
    }
    if (calls) add(rsp, kFrameBytes);
    ret();
    stubs();
  }

  // ---- 4 lanes (AVX) ----

  void constants4() {
    vbroadcastsd(ymm14, ptr[rip + abs_mask]);
    vbroadcastsd(ymm15, ptr[rip + max_finite]);
  }

  // v = (|v| <= DBL_MAX) ? v : +0 lane by lane, off the chain of dependent
  // operations as in finite_or_zero(): ymm13 is all ones in the lanes that
  // fail the test (NLE_UQ: DBL_MAX < |v| or NaN), and only if some lane
  // does, a stub clears them (~ymm13 & v, +0 there).
  void finite_or_zero4(const Ymm& v) {
    vandpd(ymm13, v, ymm14);
    vcmppd(ymm13, ymm13, ymm15, 0x16);  // NLE_UQ
    vtestpd(ymm13, ymm13);
    branch_to_stub(v.getIdx(), kLanes);
  }

  void host4(std::span<const int32_t> members, uint64_t slots) {
    push(rbx);
    push(r12);
    push(r13);
    push(r14);
    sub(rsp, 16 + kTableBytes4);  // the member index, the table; calls enter at 8 mod 16
    lea(r14, ptr[rsp + 16]);
    mov(rbx, rdi);
    mov(r12, rsi);
    mov(r13, rdx);
    vbroadcastsd(ymm0, ptr[rip + minus_inf]);
    vmovupd(yword[r12], ymm0);
    vxorpd(ymm0, ymm0, ymm0);
    vmovupd(yword[r13], ymm0);
    constants4();
    state_functions(slots, kLanes);
    for (size_t k = 0; k < members.size(); ++k) {
      call_program(members[k]);
      // Per lane: if (b > best) { best = b; winner = k; }  (GT_OQ: false
      // when unordered, as ucomisd's "above").
      vmovupd(ymm1, yword[r12]);
      vcmppd(ymm2, ymm0, ymm1, 0x1E);
      vblendvpd(ymm1, ymm1, ymm0, ymm2);
      vmovupd(yword[r12], ymm1);
      mov(rax, std::bit_cast<uint64_t>(static_cast<double>(k)));
      mov(qword[rsp], rax);
      vbroadcastsd(ymm3, qword[rsp]);
      vmovupd(ymm4, yword[r13]);
      vblendvpd(ymm4, ymm4, ymm3, ymm2);
      vmovupd(yword[r13], ymm4);
    }
    add(rsp, 16 + kTableBytes4);
    pop(r14);
    pop(r13);
    pop(r12);
    pop(rbx);
    vzeroupper();
    ret();
    stubs();
  }

  void program4(std::span<const Instruction> resolved) {
    const Plan plan = begin_program(resolved);
    const std::span<const Instruction> code = plan.steps;
    const bool calls = has_calls(code, registers);
    if (calls) sub(rsp, kFrameBytes4);
    const std::vector<uint32_t> live = live_after(code, registers);
    for (size_t k = 0; k < code.size(); ++k) {
      const Instruction& in = code[k];
      if (in.op == kLoad) {
        load_constant(in.dst, plan.values[k], kLanes);
        continue;
      }
      const Ymm x(in.dst);
      const bool src_reg = in.src < registers;
      const Ymm src_ymm(src_reg ? in.src : 0);
      const Xbyak::Address src_mem = yword[rbx + 32 * (src_reg ? 0 : in.src - registers)];
      const Xbyak::Operand& src = src_reg ? static_cast<const Xbyak::Operand&>(src_ymm)
                                          : static_cast<const Xbyak::Operand&>(src_mem);
      switch (static_cast<Op>(in.op)) {
        case Op::add: vaddpd(x, x, src); finite_or_zero4(x); break;
        case Op::sub: vsubpd(x, x, src); finite_or_zero4(x); break;
        case Op::mul: vmulpd(x, x, src); finite_or_zero4(x); break;
        case Op::div: vdivpd(x, x, src); finite_or_zero4(x); break;
        case Op::cond_negate:
          // mask = (x < s) (LT_OS, as cmpltsd); x ^= mask & sign bit.
          vcmppd(ymm13, x, src, 0x01);
          vandnpd(ymm12, ymm14, ymm13);
          vxorpd(x, x, ymm12);
          break;
        case Op::cos:
        case Op::log:
        case Op::exp: {
          if (!src_reg) {  // the host's table holds f(s_j)
            vmovupd(x, yword[r14 + 32 * slot_of(in, registers)]);
            break;
          }
          const void* f = entry(in.op, kLanes);
          const uint32_t save = live[k] & ~(1u << in.dst);
          for (int r = 0; r < registers; ++r)
            if (save & (1u << r)) vmovupd(yword[rsp + 32 * r], Ymm(r));
          if (in.src != 0) vmovapd(ymm0, Ymm(in.src));
          if (in.op == static_cast<uint8_t>(Op::log)) vandpd(ymm0, ymm0, ymm14);  // ln|s|
          mov(rax, reinterpret_cast<uint64_t>(f));
          call(rax);
          vmovapd(ymm12, ymm0);
          constants4();
          for (int r = 0; r < registers; ++r)
            if (save & (1u << r)) vmovupd(Ymm(r), yword[rsp + 32 * r]);
          finite_or_zero4(ymm12);
          vmovapd(x, ymm12);
          break;
        }
        default:
          throw std::logic_error("bid_jit: unresolved op " + std::to_string(in.op));
      }
    }
    if (calls) add(rsp, kFrameBytes4);
    ret();
    stubs();
  }

  // ---- 8 lanes (AVX-512F) ----

  void constants8() {
    vbroadcastsd(zmm14, ptr[rip + abs_mask]);
    vbroadcastsd(zmm15, ptr[rip + max_finite]);
    vbroadcastsd(zmm16, ptr[rip + sign_bit]);
  }

  // The same with 8 lanes: k1 holds the lanes that fail, and the stub
  // clears them (v ^ v where k1).
  void finite_or_zero8(const Zmm& v) {
    vpandq(zmm13, v, zmm14);
    vcmppd(k1, zmm13, zmm15, 0x16);  // NLE_UQ
    kortestw(k1, k1);
    branch_to_stub(v.getIdx(), kWideLanes);
  }

  void host8(std::span<const int32_t> members, uint64_t slots) {
    push(rbx);
    push(r12);
    push(r13);
    push(r14);
    sub(rsp, 16 + kTableBytes8);  // the member index, the table; calls enter at 8 mod 16
    lea(r14, ptr[rsp + 16]);
    mov(rbx, rdi);
    mov(r12, rsi);
    mov(r13, rdx);
    vbroadcastsd(zmm0, ptr[rip + minus_inf]);
    vmovupd(zword[r12], zmm0);
    vpxorq(zmm0, zmm0, zmm0);
    vmovupd(zword[r13], zmm0);
    constants8();
    state_functions(slots, kWideLanes);
    for (size_t k = 0; k < members.size(); ++k) {
      call_program(members[k]);
      // Per lane: if (b > best) { best = b; winner = k; }  (GT_OQ).
      vmovupd(zmm1, zword[r12]);
      vcmppd(k1, zmm0, zmm1, 0x1E);
      vmovapd(zmm1 | k1, zmm0);
      vmovupd(zword[r12], zmm1);
      mov(rax, std::bit_cast<uint64_t>(static_cast<double>(k)));
      mov(qword[rsp], rax);
      vbroadcastsd(zmm3, qword[rsp]);
      vmovupd(zmm4, zword[r13]);
      vmovapd(zmm4 | k1, zmm3);
      vmovupd(zword[r13], zmm4);
    }
    add(rsp, 16 + kTableBytes8);
    pop(r14);
    pop(r13);
    pop(r12);
    pop(rbx);
    vzeroupper();
    ret();
    stubs();
  }

  void program8(std::span<const Instruction> resolved) {
    const Plan plan = begin_program(resolved);
    const std::span<const Instruction> code = plan.steps;
    const bool calls = has_calls(code, registers);
    if (calls) sub(rsp, kFrameBytes8);
    const std::vector<uint32_t> live = live_after(code, registers);
    for (size_t k = 0; k < code.size(); ++k) {
      const Instruction& in = code[k];
      if (in.op == kLoad) {
        load_constant(in.dst, plan.values[k], kWideLanes);
        continue;
      }
      const Zmm x(in.dst);
      const bool src_reg = in.src < registers;
      const Zmm src_zmm(src_reg ? in.src : 0);
      const Xbyak::Address src_mem = zword[rbx + 64 * (src_reg ? 0 : in.src - registers)];
      const Xbyak::Operand& src = src_reg ? static_cast<const Xbyak::Operand&>(src_zmm)
                                          : static_cast<const Xbyak::Operand&>(src_mem);
      switch (static_cast<Op>(in.op)) {
        case Op::add: vaddpd(x, x, src); finite_or_zero8(x); break;
        case Op::sub: vsubpd(x, x, src); finite_or_zero8(x); break;
        case Op::mul: vmulpd(x, x, src); finite_or_zero8(x); break;
        case Op::div: vdivpd(x, x, src); finite_or_zero8(x); break;
        case Op::cond_negate:
          // k1 = (x < s) (LT_OS, as cmpltsd); x ^= sign bit where k1.
          vcmppd(k1, x, src, 0x01);
          vpxorq(x | k1, x, zmm16);
          break;
        case Op::cos:
        case Op::log:
        case Op::exp: {
          if (!src_reg) {  // the host's table holds f(s_j)
            vmovupd(x, zword[r14 + 64 * slot_of(in, registers)]);
            break;
          }
          const void* f = entry(in.op, kWideLanes);
          const uint32_t save = live[k] & ~(1u << in.dst);
          for (int r = 0; r < registers; ++r)
            if (save & (1u << r)) vmovupd(zword[rsp + 64 * r], Zmm(r));
          if (in.src != 0) vmovapd(zmm0, Zmm(in.src));
          if (in.op == static_cast<uint8_t>(Op::log)) {
            vpandq(zmm0, zmm0, zmm14);  // ln|s|
            touch_log_constant();
          }
          mov(rax, reinterpret_cast<uint64_t>(f));
          call(rax);
          vmovapd(zmm12, zmm0);
          constants8();
          for (int r = 0; r < registers; ++r)
            if (save & (1u << r)) vmovupd(Zmm(r), zword[rsp + 64 * r]);
          finite_or_zero8(zmm12);
          vmovapd(x, zmm12);
          break;
        }
        default:
          throw std::logic_error("bid_jit: unresolved op " + std::to_string(in.op));
      }
    }
    if (calls) add(rsp, kFrameBytes8);
    ret();
    stubs();
  }
};

CodeBlock::CodeBlock(int registers, size_t max_bytes, int lanes) {
  if (registers < 1 || registers > kMaxRegisters)
    throw std::invalid_argument("bid_jit: registers must be in 1.." + std::to_string(kMaxRegisters));
  if (lanes != 1 && lanes != kLanes && lanes != kWideLanes)
    throw std::invalid_argument("bid_jit: lanes must be 1, " + std::to_string(kLanes) + " or " +
                                std::to_string(kWideLanes));
  if (lanes == kLanes && !lanes_available())
    throw std::logic_error("bid_jit: 4-lane bids need a CPU with AVX");
  if (lanes == kWideLanes && !wide_available())
    throw std::logic_error("bid_jit: 8-lane bids need a CPU with AVX-512F");
  impl_ = std::make_unique<Impl>(registers, max_bytes + (lanes > 1 ? 64 : 0), lanes);
}

size_t CodeBlock::program_bytes(size_t instructions, size_t calls, int lanes) {
  // Bytes at most. 1 lane: frame 96; a two-argument op or cond_negate 32,
  // and 16 for its stub; a call with 12 registers saved and restored 256.
  // 4 lanes (VEX): frame 96; an op and its stub 48 (about 40); a call 320.
  // 8 lanes (EVEX, masks): frame 128; an op and its stub 64 (about 45); a
  // call 640 (12 saves and restores of 7-byte moves, 3 broadcasts). And in
  // every width, a constant load before each instruction and before the
  // return: 24 (a 10-byte load, 8 bytes of data).
  const size_t loads = 24 * (instructions + 1);
  if (lanes == kWideLanes) return 128 + 64 * instructions + 640 * calls + loads;
  if (lanes == kLanes) return 96 + 48 * instructions + 320 * calls + loads;
  return 96 + 48 * instructions + 256 * calls + loads;
}

size_t CodeBlock::host_bytes(size_t members, int lanes) {
  // Prologue and epilogue 64 (4 lanes: 96, 8 lanes: 128); a call and the
  // winner test 32 per member (4 lanes: 96, 8 lanes: 128); and every slot of
  // the state's functions, 128 each (about 100 at 8 lanes: the call, the
  // constants, the finite test and its stub).
  const size_t table = 128 * kSlots;
  if (lanes == kWideLanes) return 128 + 128 * members + table;
  if (lanes == kLanes) return 96 + 96 * members + table;
  return 64 + 32 * members + table;
}

CodeBlock::~CodeBlock() = default;

int CodeBlock::add_program(std::span<const Instruction> resolved) {
  if (impl_->finished || !impl_->offsets.empty())
    throw std::logic_error("bid_jit: programs come before hosts and finish()");
  for (const Instruction& in : resolved)
    if (in.op >= kNumOps || in.dst >= impl_->registers ||
        in.src >= impl_->registers + kMaxStateDim)
      throw std::invalid_argument("bid_jit: instruction not resolved for this register count");
  impl_->programs.push_back(impl_->getSize());
  impl_->program_slots.push_back(slots_read(resolved, impl_->registers));
  if (impl_->lanes == kWideLanes)
    impl_->program8(resolved);
  else if (impl_->lanes == kLanes)
    impl_->program4(resolved);
  else
    impl_->program(resolved);
  return static_cast<int>(impl_->programs.size()) - 1;
}

int CodeBlock::add_host(std::span<const int32_t> programs) {
  if (impl_->finished) throw std::logic_error("bid_jit: add_host after finish()");
  for (int32_t p : programs)
    if (p < 0 || p >= static_cast<int32_t>(impl_->programs.size()))
      throw std::invalid_argument("bid_jit: add_host with an unknown program");
  impl_->offsets.push_back(impl_->getSize());
  uint64_t slots = 0;
  for (int32_t p : programs) slots |= impl_->program_slots[static_cast<size_t>(p)];
  if (impl_->lanes == kWideLanes)
    impl_->host8(programs, slots);
  else if (impl_->lanes == kLanes)
    impl_->host4(programs, slots);
  else
    impl_->host(programs, slots);
  return static_cast<int>(impl_->offsets.size()) - 1;
}

void CodeBlock::finish() {
  if (impl_->finished) throw std::logic_error("bid_jit: finish() twice");
  impl_->setProtectModeRE();
  impl_->finished = true;
}

int CodeBlock::hosts() const { return static_cast<int>(impl_->offsets.size()); }

int CodeBlock::lanes() const { return impl_->lanes; }

LanesFn CodeBlock::lanes_host(int k) const {
  if (!impl_->finished) throw std::logic_error("bid_jit: lanes_host() before finish()");
  if (impl_->lanes == 1) throw std::logic_error("bid_jit: lanes_host() of a 1-lane block");
  const uint8_t* base = impl_->getCode();
  return reinterpret_cast<LanesFn>(const_cast<uint8_t*>(base + impl_->offsets[static_cast<size_t>(k)]));
}

HostFn CodeBlock::host(int k) const {
  if (!impl_->finished) throw std::logic_error("bid_jit: host() before finish()");
  if (impl_->lanes != 1) throw std::logic_error("bid_jit: host() of a lanes block");
  const uint8_t* base = impl_->getCode();
  return reinterpret_cast<HostFn>(const_cast<uint8_t*>(base + impl_->offsets[static_cast<size_t>(k)]));
}

size_t CodeBlock::bytes() const { return impl_->getSize(); }

#else  // no JIT in this build

bool available() { return false; }
bool lanes_available() { return false; }
bool wide_available() { return false; }

struct CodeBlock::Impl {};
size_t CodeBlock::program_bytes(size_t, size_t, int) { return 0; }
size_t CodeBlock::host_bytes(size_t, int) { return 0; }
CodeBlock::CodeBlock(int, size_t, int) { throw std::logic_error("bid_jit: this build has no JIT (SBB_JIT)"); }
CodeBlock::~CodeBlock() = default;
int CodeBlock::add_program(std::span<const Instruction>) { return -1; }
int CodeBlock::add_host(std::span<const int32_t>) { return -1; }
void CodeBlock::finish() {}
int CodeBlock::hosts() const { return 0; }
int CodeBlock::lanes() const { return 1; }
HostFn CodeBlock::host(int) const { return nullptr; }
LanesFn CodeBlock::lanes_host(int) const { return nullptr; }
size_t CodeBlock::bytes() const { return 0; }

#endif

}  // namespace sbb::jit
