// dspic-run: the firmware image that xc16-ld links (tools/bench/
// dspic_flash_xc16.py --elf) run from its reset vector on the instruction
// model of the dsPIC30F4012 (hal/host/dspic_model/cpu) with the register
// model's peripherals as its board (cpu_board.h), against a recorded
// stream, as compass-replay runs the firmware compiled for the host.
//
//   dspic-run [--mode paper|raw|vector] [--dip DEG] [--sensor-cal O1,O2,G11,G21,G22]
//             [--baud 4800|38400] [--rx FILE] [--backup FILE.json]
//             [--calibrate-first-ms N [--calibration fit|paper]]
//             [--cycles FILE] [--report FILE] [--profile FILE] [--fault KIND@MS]
//             [--stats] [--trace N[@MS]] [--check-functions]
//             IMAGE.elf STREAM.csv
//
// stdout gets exactly the bytes UART1 shifts out. The stream drives the
// same CMPS03 slave and ADC inputs as compass-replay's (StreamPlayer), and
// --rx and the stream's ship inputs the same receive line (RxSchedule,
// ReceiveLine); the settings options make the EEPROM's saved copy, which
// the image's start-up boots from (power_up_with_saved_settings). The run
// ends by compass-replay's rule: every control cycle due before the
// stream's last row runs and no other (Timer1 is held before the tick that
// would make the next one due), then the UART is given up to 5 s to send
// what the firmware queued.
//
// --calibrate-first-ms N: compass-replay calls the firmware to start a
// swing and to ask its finish; a run of the image cannot, so here the same
// goes through the receive line: UNLOCK and CAL,START at the stream's first
// row, CAL,FINISH (FIT or PAPER) at N ms, merged with --rx. The output then
// holds their answers: compass-replay with those lines in its --rx gives
// the same bytes.
//
// --cycles FILE: a row for each main-loop pass that ran a control cycle
// ("cycle"), each pass that ran a step of a calibration finish ("finish"),
// and each interrupt handler's run ("isr", with its latency from its
// request, its flag and enable both set, to its first instruction):
// kind,name,start_cycle,cycles,latency.
// A pass is one turn of main's loop (FlashedBoard::loop_once: poll(),
// which cc1 inlines into main, then the watchdog's feed after a control
// cycle), from the loop's head to its next arrival there, its interrupts
// included (the AVR proxy times poll() alone, a few cycles fewer); a
// handler is its entry (3 cycles), its body and its RETFIE.
// --report FILE: the run's figures as key=value lines (tools/budgets.py).
// --profile FILE: the cycles spent in each function (its own instructions
// and the interrupts' entries between them) and how often it was entered.
// --check-functions: the image's arithmetic functions held to the host's
// compile of the same C++ at every call (function_check.h); exit 6 when
// any differs.
// --trace N[@MS]: the first N instructions from MS ms of the model's clock,
// with W0-W15 and SR, to stderr (a debugging aid, as dspic-bare's).
// --fault KIND@MS: the test equipment's fault at MS ms of the stream:
//   address  the next word access through a pointer register (W0-W14) is
//            made misaligned (the register's bit 0 set);
//   stack    W15 is moved to SPLIM at the next call or LNK, which then
//            pushes past it;
//   math     the next DIV's divisor register is made 0;
//   timer1   Timer1 is stopped (T1CON.TON cleared), so the clock freezes.
// Each is followed, as on the part, by a trap's handler or a frozen loop,
// the watchdog's reset and the next start's RESET TXT.
//
// Exit status: 0; 2 on a bad command line, image or stream; 4 when the
// watchdog reset the part with no fault injected (a pass went 512 ms
// without a control cycle); 5 when the model stopped (an instruction it
// does not execute, a sleep nothing wakes), with a message naming it; 6
// when --check-functions found a difference.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "backup.h"
#include "clock_config.h"
#include "compass/settings.h"
#include "cpu.h"
#include "dspic_model/cpu_board.h"
#include "dspic_model/mcu_model.h"
#include "dspic_model/sfr_names.h"
#include "dspic_model/target_api.h"
#include "disasm.h"
#include "elf_image.h"
#include "function_check.h"
#include "model_bus.h"
#include "replay.h"
#include "rx_script.h"
#include "settings_commands.h"
#include "stream.h"
#include "tick.h"
#include "uart1.h"

namespace {

constexpr const char* kUsage =
    "usage: dspic-run [--mode paper|raw|vector] [--dip DEG] [--sensor-cal O1,O2,G11,G21,G22]\n"
    "                 [--baud 4800|38400] [--rx FILE] [--backup FILE.json]\n"
    "                 [--calibrate-first-ms N [--calibration fit|paper]]\n"
    "                 [--cycles FILE] [--report FILE] [--profile FILE] [--fault address|stack|math|timer1@MS]\n"
    "                 [--stats] [--trace N[@MS]] [--check-functions]\n"
    "                 IMAGE.elf STREAM.csv\n";

constexpr uint64_t kCyclesPerMs = dspic::kFcy / 1000u;
constexpr uint64_t kDrainMs = 5000;  // compass-replay's
constexpr uint8_t kPaint = 0xC5;     // RAM at power-up, for the stack's high-water mark

int usage_error(const std::string& why) {
  std::cerr << "dspic-run: " << why << "\n" << kUsage;
  return 2;
}

bool parse_number(const std::string& s, double lo, double hi, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0' && out >= lo && out <= hi;
}

std::string with_checksum(const std::string& body) { return host::nmea_with_checksum(body); }

enum class Fault : uint8_t { None, Address, Stack, Math, Timer1 };

struct Options {
  compass::Settings settings = compass::kDefaultSettings;
  uint32_t baud = 4800;
  uint32_t calibrate_first_ms = 0;
  bool calibrate_paper = false;
  std::string rx_path, image_path, stream_path, cycles_path, report_path, profile_path;
  Fault fault = Fault::None;
  uint32_t fault_ms = 0;
  bool stats = false;
  bool check_functions = false;
  uint64_t trace_count = 0;
  uint32_t trace_from_ms = 0;
};

// Returns 0 when parsed, else the exit status.
int parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--backup" && has_value) {
      const std::string path = argv[++i];
      try {
        const host::Backup backup = host::read_backup(path);
        try {
          o.settings = host::settings_from_backup(backup);
        } catch (const std::runtime_error& e) {
          throw std::runtime_error(path + ": " + e.what());
        }
      } catch (const std::runtime_error& e) {
        std::cerr << "dspic-run: " << e.what() << "\n";
        return 2;
      }
      o.baud = o.settings.baud;
    } else if (arg == "--mode" && has_value) {
      const std::string mode = argv[++i];
      if (mode == "paper") {
        o.settings.mode = compass::HeadingMode::kPaper;
      } else if (mode == "raw") {
        o.settings.mode = compass::HeadingMode::kRaw;
      } else if (mode == "vector") {
        o.settings.mode = compass::HeadingMode::kVector;
      } else {
        return usage_error("unknown mode '" + mode + "'");
      }
    } else if (arg == "--dip" && has_value) {
      double dip = 0;
      if (!parse_number(argv[++i], -80, 80, dip)) return usage_error("--dip takes degrees in -80..80");
      o.settings.dip_cdeg = static_cast<int16_t>(std::lround(dip * 100));
    } else if (arg == "--calibrate-first-ms" && has_value) {
      double ms = 0;
      if (!parse_number(argv[++i], 1, 4e9, ms)) return usage_error("--calibrate-first-ms takes ms");
      o.calibrate_first_ms = static_cast<uint32_t>(ms);
    } else if (arg == "--calibration" && has_value) {
      const std::string m = argv[++i];
      if (m != "fit" && m != "paper") return usage_error("--calibration is fit or paper");
      o.calibrate_paper = m == "paper";
    } else if (arg == "--sensor-cal" && has_value) {
      long v[5];
      if (std::sscanf(argv[++i], "%ld,%ld,%ld,%ld,%ld", &v[0], &v[1], &v[2], &v[3], &v[4]) != 5) {
        return usage_error("--sensor-cal takes O1,O2,G11,G21,G22 (gains in Q16)");
      }
      o.settings.sensor = compass::SensorCalibration{
          static_cast<int16_t>(v[0]), static_cast<int16_t>(v[1]), static_cast<int32_t>(v[2]),
          static_cast<int32_t>(v[3]), static_cast<int32_t>(v[4]), static_cast<uint16_t>(compass::kCalibratedField)};
    } else if (arg == "--baud" && has_value) {
      const std::string b = argv[++i];
      if (b != "4800" && b != "38400") return usage_error("--baud is 4800 or 38400");
      o.settings.baud = static_cast<uint32_t>(std::stoul(b));
      o.baud = o.settings.baud;
    } else if (arg == "--rx" && has_value) {
      o.rx_path = argv[++i];
    } else if (arg == "--cycles" && has_value) {
      o.cycles_path = argv[++i];
    } else if (arg == "--profile" && has_value) {
      o.profile_path = argv[++i];
    } else if (arg == "--report" && has_value) {
      o.report_path = argv[++i];
    } else if (arg == "--fault" && has_value) {
      const std::string f = argv[++i];
      const size_t at = f.find('@');
      double ms = 0;
      if (at == std::string::npos || !parse_number(f.substr(at + 1), 0, 4e9, ms)) {
        return usage_error("--fault takes KIND@MS");
      }
      const std::string kind = f.substr(0, at);
      o.fault = kind == "address" ? Fault::Address
                : kind == "stack" ? Fault::Stack
                : kind == "math"  ? Fault::Math
                : kind == "timer1" ? Fault::Timer1
                                   : Fault::None;
      if (o.fault == Fault::None) return usage_error("--fault is address, stack, math or timer1");
      o.fault_ms = static_cast<uint32_t>(ms);
    } else if (arg == "--trace" && has_value) {
      const std::string t = argv[++i];
      const size_t at = t.find('@');
      o.trace_count = std::strtoull(t.c_str(), nullptr, 10);
      o.trace_from_ms = at == std::string::npos ? 0 : static_cast<uint32_t>(std::strtoul(t.c_str() + at + 1, nullptr, 10));
      if (o.trace_count == 0) return usage_error("--trace takes N[@MS]");
    } else if (arg == "--check-functions") {
      o.check_functions = true;
    } else if (arg == "--stats") {
      o.stats = true;
    } else if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else if (!arg.empty() && arg[0] == '-') {
      return usage_error("unknown or incomplete option '" + arg + "'");
    } else if (o.image_path.empty()) {
      o.image_path = arg;
    } else if (o.stream_path.empty()) {
      o.stream_path = arg;
    } else {
      return usage_error("more than an image and a stream given");
    }
  }
  if (o.stream_path.empty()) return usage_error("an image and a stream are needed");
  if (compass::validate(o.settings) != compass::SettingsError::kNone) {
    return usage_error("the settings given are out of range");
  }
  return 0;
}

// What the image is, found by its symbols.
struct ImageMap {
  std::vector<uint32_t> loop_heads, loop_back_edges;  // main's loop (find_main_loop): program addresses
  uint32_t finish_step = 0;  // program address; 0 if not found
  uint16_t sp_init = 0, splim_init = 0;
  uint16_t tx_head = 0, tx_tail = 0;  // Uart1's ring indices (data addresses)
  uint16_t uart_counters = 0;
};

bool symbol_ending(const dspic::ElfImage& image, const std::string& suffix, uint32_t& value) {
  for (const dspic::ElfSymbol& s : image.symbols) {
    if (s.name.size() >= suffix.size() && s.name.compare(s.name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      value = s.value;
      return true;
    }
  }
  return false;
}

// main's loop (for (;;) FlashedBoard::loop_once(firmware), Firmware::poll()
// inlined into it): its back edges are the branches back within main to
// the straight run of instructions that begins the loop, after the
// start-up's call and before the first branch (a loop inside the body
// would have its head after one). cc1 makes two: back to the top after a
// control cycle (the cycle count read again, the watchdog fed) and back
// past that read after a pass that ran none.
void find_main_loop(const dspic::ElfImage& image, const std::string& name, uint32_t main, ImageMap& m) {
  const auto word = [&](uint32_t a) {
    const auto it = image.words.find(a);
    return it == image.words.end() ? 0u : it->second;
  };
  uint32_t straight_end = 0;  // the first branch after main's first instruction
  std::vector<std::pair<uint32_t, uint32_t>> back;  // (branch, target)
  for (uint32_t pc = main, n = 0; n < 8192; ++n) {
    const std::string w = image.where(pc);
    if (w.compare(0, name.size(), name) != 0 || (w.size() > name.size() && w[name.size()] != '+')) break;
    const dspic::Insn insn = dspic::decode(word(pc), word(pc + 2), pc);
    const bool branch = insn.op == dspic::Op::Bra || insn.op == dspic::Op::BraAlways;
    if (pc != main && straight_end == 0 && (branch || insn.op == dspic::Op::Goto || insn.op == dspic::Op::BraW ||
                                            insn.op == dspic::Op::GotoW || insn.op == dspic::Op::CpSkip)) {
      straight_end = pc;
    }
    if (branch) {
      const uint32_t target = static_cast<uint32_t>(insn.imm) & 0x7FFFFEu;
      if (target > main && target <= pc) back.emplace_back(pc, target);
    }
    pc += 2u * insn.words;
  }
  for (const auto& [from, to] : back) {
    if (to < straight_end) {
      m.loop_back_edges.push_back(from);
      m.loop_heads.push_back(to);
    }
  }
}

// Uart1's State (uart1.h, private) as laid out on the part: the two rings,
// the counters, kStamps (4) stamps of a 16-bit time and an index, then the
// ring indices. The layout is the same on the host and the part (bytes
// and 16-bit words, each at its own size's alignment); the runs' ends and
// counters read it, and the byte-for-byte tests fail if it drifts.
constexpr uint16_t kUartStamps = 4;
constexpr uint16_t kUartCountersOffset = 2 * dspic::Uart1<host::ModelBus, dspic::Tick<host::ModelBus>>::kRingBytes;
constexpr uint16_t kUartTxHeadOffset =
    kUartCountersOffset + sizeof(dspic::UartCounters) + kUartStamps * (2 + 1);

ImageMap map_image(const dspic::ElfImage& image) {
  ImageMap m;
  uint32_t v = 0;
  std::string main_name = "__Z4mainv";  // clang mangles a freestanding main
  if (!image.find(main_name, v)) {
    main_name = "_main";
    if (!image.find(main_name, v)) v = 0;
  }
  if (v != 0) find_main_loop(image, main_name, v, m);
  if (symbol_ending(image, "8FirmwareIN12_GLOBAL__N_112FlashedBoardEE11finish_stepEv", v)) m.finish_step = v;
  if (image.find("__SP_init", v)) m.sp_init = static_cast<uint16_t>(v);
  if (image.find("__SPLIM_init", v)) m.splim_init = static_cast<uint16_t>(v);
  if (symbol_ending(image, "5Uart1IN12_GLOBAL__N_110FlashedBusENS_4TickIS2_EEE2s_E", v)) {
    m.uart_counters = static_cast<uint16_t>(v + kUartCountersOffset);
    m.tx_head = static_cast<uint16_t>(v + kUartTxHeadOffset);
    m.tx_tail = static_cast<uint16_t>(m.tx_head + 1);
  }
  return m;
}

// The UART's bytes to stdout as they are sent, each line flushed to a
// terminal or a pipe (compass-replay's rule).
class Out {
 public:
  Out() {
    struct stat st {};
    flush_lines_ = isatty(STDOUT_FILENO) != 0 || (fstat(STDOUT_FILENO, &st) == 0 && S_ISFIFO(st.st_mode));
  }
  void write(const std::string& bytes) {
    if (bytes.empty()) return;
    std::fwrite(bytes.data(), 1, bytes.size(), stdout);
    if (flush_lines_ && bytes.find('\n') != std::string::npos) std::fflush(stdout);
  }

 private:
  bool flush_lines_ = false;
};

struct Worst {
  uint64_t worst = 0, total = 0, count = 0;
  void add(uint64_t v) {
    worst = v > worst ? v : worst;
    total += v;
    ++count;
  }
  uint64_t mean() const { return count ? total / count : 0; }
};

// The measurements and the fault injection, seen instruction by
// instruction (the CPU's tracer): only when asked for, since they slow it.
class Probe {
 public:
  Probe(dspic::Cpu& cpu, host::Mcu& mcu, const ImageMap& map, const dspic::ElfImage& image, std::FILE* rows)
      : cpu_(cpu), mcu_(mcu), map_(map), image_(image), rows_(rows) {}

  static void trace(void* context, const dspic::Cpu&, const dspic::Insn& insn) {
    static_cast<Probe*>(context)->step(insn);
  }

  void interrupt(int irq, uint64_t now) {
    in_handler_ = true;
    handler_irq_ = irq;
    handler_start_ = now - 3;  // the exception's entry
    handler_latency_ = now - mcu_.interrupt_requested_at(static_cast<uint8_t>(irq));
  }
  void clrwdt() {
    if (in_pass_) pass_fed_watchdog_ = true;
  }
  // A reset ends the pass and any handler it was in, uncounted.
  void reset() {
    in_pass_ = false;
    in_handler_ = false;
    back_edge_taken_ = false;
  }
  void arm(Fault f) { fault_ = f; }
  // --profile: cycles by function (each instruction's, and the time until
  // the next, its interrupts' entries included).
  void enable_profile() {
    profile_.assign(0x4000, 0);
    executed_.assign(0x4000, 0);
  }
  void write_profile(std::FILE* f) const {
    // cycles, entries (runs of the function's first instruction), name
    std::map<std::string, std::pair<uint64_t, uint64_t>> by;
    for (uint32_t i = 0; i < profile_.size(); ++i) {
      if (!profile_[i] && !executed_[i]) continue;
      std::string w = image_.where(2 * i);
      const size_t plus = w.find('+');
      if (plus != std::string::npos) {
        w.resize(plus);
      } else {
        by[w].second += executed_[i];
      }
      by[w].first += profile_[i];
    }
    std::vector<std::pair<std::pair<uint64_t, uint64_t>, std::string>> sorted;
    for (const auto& [name, c] : by) sorted.emplace_back(c, name);
    std::sort(sorted.rbegin(), sorted.rend());
    std::fprintf(f, "cycles,entries,function\n");
    for (const auto& [c, name] : sorted) {
      std::fprintf(f, "%llu,%llu,%s\n", static_cast<unsigned long long>(c.first),
                   static_cast<unsigned long long>(c.second), name.c_str());
    }
  }
  // What the fault injection did, once (empty until it has), and the cycle.
  std::string take_fault_note() { return std::exchange(fault_note_, std::string()); }
  uint64_t fault_cycle() const { return fault_cycle_; }

  uint64_t trace_left = 0, trace_from = 0;  // --trace: instructions to print, from this cycle
  dspic_run::FunctionCheck* check = nullptr;  // --check-functions
  Worst cycle_, finish_, background_;
  Worst handler_[16], latency_[16];
  uint16_t max_sp = 0;

  std::string irq_name(int irq) const {
    const std::string w = image_.where(cpu_.flash_word(0x04u + 2u * (8u + static_cast<uint32_t>(irq))) & 0x7FFFFEu);
    return w.empty() ? "irq" + std::to_string(irq) : w;
  }

 private:
  void classify(const char* kind, Worst& into) {
    into.add(pass_cycles_);
    if (rows_) std::fprintf(rows_, "%s,poll,%llu,%llu,\n", kind, static_cast<unsigned long long>(pass_start_),
                            static_cast<unsigned long long>(pass_cycles_));
  }

  void step(const dspic::Insn& insn) {
    const uint32_t pc = cpu_.pc();
    if (check) check->step(cpu_, insn);
    if (trace_left && cpu_.cycles() >= trace_from) {
      --trace_left;
      std::fprintf(stderr, "%06x %-30s", pc, dspic::disassemble(insn, cpu_.flash_word(pc), pc).c_str());
      for (int r = 0; r < 16; ++r) std::fprintf(stderr, " %04x", cpu_.w(r));
      std::fprintf(stderr, " sr %04x %s\n", cpu_.sr(), image_.where(pc).c_str());
    }
    if (!profile_.empty()) {
      profile_[last_pc_ >> 1] += cpu_.cycles() - last_cycles_;
      if (pc < 0x8000) ++executed_[pc >> 1];
      last_pc_ = pc < 0x8000 ? pc : 0;
      last_cycles_ = cpu_.cycles();
    }
    const uint16_t sp = cpu_.w(15);
    if (sp > max_sp) max_sp = sp;
    if (fault_ != Fault::None) inject(insn);
    const auto in = [](const std::vector<uint32_t>& v, uint32_t a) { return std::find(v.begin(), v.end(), a) != v.end(); };
    // A turn of main's loop ends at a back edge taken (the next instruction
    // of main's is the edge's target), and the first begins at the loop's
    // head after the start-up.
    const bool at_head = !in_handler_ && in(map_.loop_heads, pc) && (back_edge_taken_ || !in_pass_);
    if (!in_handler_) back_edge_taken_ = in(map_.loop_back_edges, pc);
    if (at_head) {
      if (in_pass_) {
        pass_cycles_ = cpu_.cycles() - pass_start_;
        if (pass_fed_watchdog_) {  // loop_once feeds it after a poll() that ran a control cycle
          classify("cycle", cycle_);
        } else if (pass_finish_) {
          classify("finish", finish_);
        } else {
          background_.add(pass_cycles_);
        }
      }
      in_pass_ = true;
      pass_finish_ = false;
      pass_fed_watchdog_ = false;
      pass_start_ = cpu_.cycles();
    } else if (in_pass_ && pc == map_.finish_step && map_.finish_step != 0) {
      pass_finish_ = true;
    }
    if (in_handler_ && insn.op == dspic::Op::Retfie) {
      in_handler_ = false;
      const uint64_t cycles = cpu_.cycles() + 3 - handler_start_;
      handler_[handler_irq_ & 15].add(cycles);
      latency_[handler_irq_ & 15].add(handler_latency_);
      if (rows_) std::fprintf(rows_, "isr,%s,%llu,%llu,%llu\n", irq_name(handler_irq_).c_str(),
                              static_cast<unsigned long long>(handler_start_), static_cast<unsigned long long>(cycles),
                              static_cast<unsigned long long>(handler_latency_));
    }
  }

  static bool pointer_mode(dspic::Mode m) {
    using dspic::Mode;
    return m == Mode::Indirect || m == Mode::PostInc || m == Mode::PostDec || m == Mode::PreInc ||
           m == Mode::PreDec || m == Mode::Indexed || m == Mode::Offset;
  }

  void inject(const dspic::Insn& insn) {
    char note[160];
    switch (fault_) {
      case Fault::Address: {
        // A word MOV through a pointer register other than W15.
        if (insn.op != dspic::Op::Mov || insn.byte) return;
        uint8_t reg = 0xFF;
        if (pointer_mode(insn.src_mode) && insn.src_reg != 15) {
          reg = insn.src_reg;
        } else if (pointer_mode(insn.dst_mode) && insn.dst_reg != 15) {
          reg = insn.dst_reg;
        }
        if (reg == 0xFF) return;
        cpu_.set_w(reg, static_cast<uint16_t>(cpu_.w(reg) | 1u));
        std::snprintf(note, sizeof note, "W%u made odd (0x%04x) before the MOV at 0x%06x (%s)", reg, cpu_.w(reg),
                      cpu_.pc(), image_.where(cpu_.pc()).c_str());
        break;
      }
      case Fault::Stack:
        // At the next call or frame, so that it pushes past SPLIM.
        if (in_handler_ || !(insn.op == dspic::Op::Call || insn.op == dspic::Op::Rcall || insn.op == dspic::Op::CallW ||
                             insn.op == dspic::Op::RcallW || insn.op == dspic::Op::Lnk)) {
          return;
        }
        std::snprintf(note, sizeof note, "W15 moved from 0x%04x to SPLIM 0x%04x at 0x%06x (%s)", cpu_.w(15),
                      cpu_.splim(), cpu_.pc(), image_.where(cpu_.pc()).c_str());
        cpu_.set_w(15, cpu_.splim());
        break;
      case Fault::Math:
        if (insn.op != dspic::Op::Div || cpu_.rcount() != 17) return;
        std::snprintf(note, sizeof note, "W%u, the divisor (0x%04x), made 0 before the DIV at 0x%06x (%s)",
                      insn.src_reg, cpu_.w(insn.src_reg), cpu_.pc(), image_.where(cpu_.pc()).c_str());
        cpu_.set_w(insn.src_reg, 0);
        break;
      default:
        return;
    }
    fault_note_ = note;
    fault_cycle_ = cpu_.cycles();
    fault_ = Fault::None;
  }

  dspic::Cpu& cpu_;
  host::Mcu& mcu_;
  const ImageMap& map_;
  const dspic::ElfImage& image_;
  std::FILE* rows_;
  bool in_pass_ = false, pass_finish_ = false, pass_fed_watchdog_ = false, back_edge_taken_ = false;
  uint64_t pass_start_ = 0, pass_cycles_ = 0;
  bool in_handler_ = false;
  int handler_irq_ = 0;
  uint64_t handler_start_ = 0, handler_latency_ = 0;
  Fault fault_ = Fault::None;
  std::string fault_note_;
  uint64_t fault_cycle_ = 0;
  std::vector<uint64_t> profile_, executed_;
  uint32_t last_pc_ = 0;
  uint64_t last_cycles_ = 0;
};

uint32_t last_row_ms(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw host::StreamError(path, 0, 0, "cannot open file");
  host::StreamReader rows(f, path);
  host::StreamRow r;
  uint32_t last = 0;
  bool any = false;
  while (rows.next(r)) {
    last = r.t_ms;
    any = true;
  }
  if (!any) throw host::StreamError(path, 0, 0, "stream has no rows");
  return last;
}

// compass-replay's start-up costs only its register accesses: the part's
// timers start this many cycles after its reset (the T3CON write that
// starts the ADC's trigger, which restarts Timer1 too: timers.h). The
// world's clock is set to it (main): the part's own start-up, crt0 and
// init, longer on the instruction model, runs while the world waits, so
// that the ADC's blocks fall on the stream's rows where compass-replay's
// do (a block that straddles two rows sums a part of each).
uint64_t host_startup_cycles(const compass::Settings& settings) {
  host::Mcu& mcu = host::Mcu::instance();
  if (!host::power_up_with_saved_settings(settings)) return 0;
  uint64_t started = 0;
  mcu.timer_written = [&](uint16_t address, uint16_t value, uint64_t cycle) {
    if (address == host::sfr::T3CON && (value & host::mask(host::bit::TON))) started = cycle;
  };
  host::target::restart_after_reset();
  mcu.timer_written = nullptr;
  return started;
}

// The image on an erased part takes the settings by commands and saves
// them: the EEPROM then holds the copy its start-up boots from. The world
// holds the stream's first row meanwhile. False, with the answer, when a
// command is refused or the save does not end.
bool commission(const dspic::ElfImage& image, const std::vector<std::string>& lines, const host::StreamRow& row,
                std::string& error) {
  host::Mcu& mcu = host::Mcu::instance();
  mcu.power_on(true);
  const std::vector<host::StreamRow> rows{row};
  host::VectorRows source(rows);
  host::StreamPlayer player(source);
  player.attach(mcu);
  host::CpuBoard board(mcu, image);
  dspic::Cpu cpu(board);
  board.attach(cpu);
  cpu.load(image);
  std::memset(cpu.ram(), kPaint, dspic::Cpu::kRamEnd - dspic::Cpu::kRamStart);
  cpu.reset();
  host::ReceiveLine line;
  for (size_t i = 0; i < lines.size(); ++i) line.put_line(mcu, lines[i], (100 + 100 * i) * kCyclesPerMs);
  std::string heard, wire;
  constexpr uint64_t kLimitMs = 30000;
  for (uint64_t ms = 1; ms <= kLimitMs; ++ms) {
    if (cpu.run(ms * kCyclesPerMs) != dspic::Stop::CycleLimit) {
      error = "the model stopped: " + cpu.fault().message;
      return false;
    }
    mcu.take_uart_wire(wire);
    heard += wire;
    wire.clear();
    const size_t err = heard.find("$PKMZR,ERR");
    if (err != std::string::npos && heard.find('\n', err) != std::string::npos) {
      error = "answered " + heard.substr(err, heard.find('\r', err) - err);
      return false;
    }
    if (heard.find("$PKMZR,OK,SAVE") != std::string::npos) return true;
  }
  error = "no $PKMZR,OK,SAVE within 30 s";
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int status = parse(argc, argv, o)) return status;

  dspic::ElfImage image;
  std::string error;
  if (!dspic::load_elf(o.image_path, image, error)) {
    std::cerr << "dspic-run: " << error << "\n";
    return 2;
  }
  const ImageMap map = map_image(image);
  if (map.sp_init == 0 || map.tx_head == 0 || map.loop_heads.empty()) {
    std::cerr << "dspic-run: " << o.image_path << " is not the firmware image (no __SP_init, Uart1's state or main's loop)\n";
    return 2;
  }

  std::vector<host::RxLine> rx;
  uint32_t t_last = 0;
  std::ifstream stream_file(o.stream_path);
  try {
    t_last = last_row_ms(o.stream_path);
    if (!o.rx_path.empty()) rx = host::load_rx_script(o.rx_path);
  } catch (const host::StreamError& e) {
    std::cerr << "dspic-run: " << e.what() << "\n";
    return 2;
  }
  host::StreamReader rows(stream_file, o.stream_path);

  host::Mcu& mcu = host::Mcu::instance();
  const uint64_t host_start = host_startup_cycles(o.settings);
  if (host_start == 0) {
    std::cerr << "dspic-run: the host model's start-up did not start Timer3\n";
    return 1;
  }
  // The settings are the EEPROM's saved copy at power-up, as compass-replay
  // has them; the image's layout of them is its own, so it writes them
  // itself, commissioned through its receive line (settings_commands.h).
  {
    host::StreamRow first;
    std::ifstream again(o.stream_path);
    host::StreamReader first_rows(again, o.stream_path);
    if (!first_rows.next(first)) return 2;
    std::string why;
    const std::vector<std::string> lines = host::settings_commands(o.settings, why);
    if (lines.empty() || !commission(image, lines, first, why)) {
      std::cerr << "dspic-run: the settings could not be given to the image: " << why << "\n";
      return 1;
    }
    const auto cells = mcu.eeprom;
    mcu.power_on(true);
    mcu.eeprom = cells;
  }
  std::unique_ptr<host::StreamPlayer> player;
  try {
    player = std::make_unique<host::StreamPlayer>(rows);
  } catch (const host::StreamError& e) {
    std::cerr << "dspic-run: " << e.what() << "\n";
    return 2;
  }
  const uint32_t t0 = player->first_ms();
  player->attach(mcu);

  if (o.calibrate_first_ms > 0) {
    // compass-replay's --calibrate-first-ms, through the receive line.
    std::vector<host::RxLine> cal = {{t0, with_checksum("PKMZC,UNLOCK")}, {t0, with_checksum("PKMZC,CAL,START")},
                                     {t0 + o.calibrate_first_ms,
                                      with_checksum(o.calibrate_paper ? "PKMZC,CAL,FINISH,PAPER" : "PKMZC,CAL,FINISH,FIT")}};
    std::vector<host::RxLine> merged;
    size_t a = 0, b = 0;
    while (a < cal.size() || b < rx.size()) {
      if (b >= rx.size() || (a < cal.size() && cal[a].t_ms <= rx[b].t_ms)) {
        merged.push_back(cal[a++]);
      } else {
        merged.push_back(rx[b++]);
      }
    }
    rx = std::move(merged);
  }

  host::CpuBoard board(mcu, image);
  dspic::Cpu cpu(board);
  board.attach(cpu);
  cpu.load(image);
  std::memset(cpu.ram(), kPaint, dspic::Cpu::kRamEnd - dspic::Cpu::kRamStart);
  cpu.reset();

  // The world's clock: the model's cycles less `origin`, set as the part
  // starts its timers after each reset (host_startup_cycles), so that they
  // start when compass-replay's do after the same reset.
  uint64_t origin = 0, reset_world = 0;
  bool starting = true;   // from a reset to the first control cycle
  bool timed = false;     // the world's clock set since the last reset: the receive line runs
  // A character's time on the receive line: the line's speed, as the UART
  // is set once the part has started (compass-replay's start takes no
  // time, so its UART is always at it); the saved settings' at power-up.
  uint64_t char_cycles = 160u * (uint64_t{dspic::uart_brg(o.baud)} + 1u);
  const auto world = [&](uint64_t cycle) { return cycle > origin ? cycle - origin : 0; };
  mcu.timer_written = [&](uint16_t address, uint16_t value, uint64_t cycle) {
    if (address != host::sfr::T3CON || !(value & host::mask(host::bit::TON))) return;
    const uint64_t at = reset_world + host_start;  // on the world's clock
    origin = cycle > at ? cycle - at : 0;
    player->set_origin(origin);
    timed = true;
  };

  // compass-replay's end: the cycle due at firmware ms N runs when
  // t0 + offset + N < the last row (offset: the world's ms at the last
  // reset). Timer1 is held after K - 1 ticks, K = last - t0 - offset.
  uint32_t offset_ms = 0;
  const auto hold = [&] {
    const int64_t k = int64_t{t_last} - t0 - offset_ms;
    mcu.timer1_hold_after = static_cast<uint32_t>(k > 1 ? k - 1 : 0);
  };
  hold();

  std::FILE* rows_file = nullptr;
  if (!o.cycles_path.empty()) {
    rows_file = std::fopen(o.cycles_path.c_str(), "w");
    if (!rows_file) {
      std::cerr << "dspic-run: cannot write " << o.cycles_path << "\n";
      return 2;
    }
    std::fprintf(rows_file, "kind,name,start_cycle,cycles,latency\n");
  }
  const bool probing = o.check_functions || o.trace_count != 0 || rows_file != nullptr || !o.report_path.empty() || o.fault != Fault::None ||
                       !o.profile_path.empty();
  Probe probe(cpu, mcu, map, image, rows_file);
  if (!o.profile_path.empty()) probe.enable_profile();
  dspic_run::FunctionCheck check(image, cpu.ram());
  if (o.check_functions) probe.check = &check;
  probe.trace_left = o.trace_count;
  probe.trace_from = uint64_t{o.trace_from_ms} * kCyclesPerMs;
  if (probing) cpu.set_tracer(&Probe::trace, &probe);

  uint32_t resets = 0;
  bool fault_reset_seen = false;
  board.on_reset = [&](host::CpuBoard::ResetKind kind, uint64_t cycle) {
    ++resets;
    probe.reset();
    reset_world = world(cycle);
    starting = true;
    timed = false;
    offset_ms = static_cast<uint32_t>(reset_world / kCyclesPerMs);
    hold();
    if (kind == host::CpuBoard::ResetKind::Watchdog && o.fault != Fault::None) fault_reset_seen = true;
    const char* what = kind == host::CpuBoard::ResetKind::Software ? "RESET instruction"
                       : kind == host::CpuBoard::ResetKind::Watchdog ? "watchdog time-out"
                                                                      : "hard trap conflict";
    if (o.stats || o.fault != Fault::None) {
      std::fprintf(stderr, "dspic-run: %s at %.3f ms: the part resets\n", what,
                   static_cast<double>(reset_world) / kCyclesPerMs);
    }
  };
  board.on_interrupt = [&](int irq, uint64_t now) { if (probing) probe.interrupt(irq, now); };
  board.on_clrwdt = [&](uint64_t) {
    starting = false;
    if (probing) probe.clrwdt();
  };
  board.on_trap = [&](dspic::TrapKind kind, uint64_t now) {
    std::fprintf(stderr, "dspic-run: %s trap at %.3f ms (PC 0x%06x %s)\n", dspic::trap_name(kind),
                 static_cast<double>(world(now)) / kCyclesPerMs, cpu.pc(), image.where(cpu.pc()).c_str());
  };

  host::RxSchedule schedule(rx, *player);
  host::ReceiveLine line;
  std::vector<host::RxLine> due;
  // As compass-replay: the lines due by the next ms, each at its time on
  // the world's clock, its characters at the line's speed. What reaches
  // the part before its start-up has opened its UART is lost, as on the
  // part.
  const auto put_due = [&] {
    if (!timed) return;
    if (!starting && mcu.peek(host::sfr::U1MODE) & host::mask(host::bit::UARTEN)) {
      char_cycles = 160u * (uint64_t{mcu.peek(host::sfr::U1BRG)} + 1u);
    }
    schedule.take_due(static_cast<uint32_t>(t0 + world(cpu.cycles()) / kCyclesPerMs + 1), due);
    for (const host::RxLine& l : due) {
      line.put_line(mcu, l.bytes, std::max(origin + mcu.ms_to_cycles(l.t_ms > t0 ? l.t_ms - t0 : 0), cpu.cycles()),
                    char_cycles);
    }
    due.clear();
  };
  Out out;
  std::string sent;
  bool fault_armed = false;
  const uint64_t fault_world = uint64_t{o.fault_ms} * kCyclesPerMs;

  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  std::optional<uint64_t> drain_end;
  int status = 0;
  for (;;) {
    const uint64_t until = (cpu.cycles() / kCyclesPerMs + 1) * kCyclesPerMs;
    const dspic::Stop stop = cpu.run(until);
    if (stop != dspic::Stop::CycleLimit) {
      std::fprintf(stderr, "dspic-run: the model stopped at %.3f ms: %s%s\n",
                   static_cast<double>(cpu.cycles()) / kCyclesPerMs, cpu.fault().message.c_str(),
                   image.where(cpu.fault().pc).empty() ? "" : (" in " + image.where(cpu.fault().pc)).c_str());
      status = 5;
      break;
    }
    if (o.fault != Fault::None && !fault_armed && !starting && world(cpu.cycles()) >= fault_world) {
      fault_armed = true;
      if (o.fault == Fault::Timer1) {
        mcu.write(host::sfr::T1CON, static_cast<uint16_t>(mcu.peek(host::sfr::T1CON) & ~host::mask(host::bit::TON)));
        std::fprintf(stderr, "dspic-run: fault at %.3f ms: Timer1 stopped (T1CON.TON cleared)\n",
                     static_cast<double>(world(cpu.cycles())) / kCyclesPerMs);
      } else {
        probe.arm(o.fault);
      }
    }
    if (fault_armed) {
      const std::string note = probe.take_fault_note();
      if (!note.empty()) {
        std::fprintf(stderr, "dspic-run: fault at %.3f ms: %s\n",
                     static_cast<double>(world(probe.fault_cycle())) / kCyclesPerMs, note.c_str());
      }
    }
    if (!mcu.timer1_held()) {
      put_due();
    } else if (!drain_end) {
      drain_end = cpu.cycles() + kDrainMs * kCyclesPerMs;
    }
    mcu.take_uart_wire(sent);
    out.write(sent);
    sent.clear();
    if (drain_end) {
      const bool ring_empty = cpu.ram()[map.tx_head - dspic::Cpu::kRamStart] == cpu.ram()[map.tx_tail - dspic::Cpu::kRamStart];
      if ((ring_empty && mcu.uart_idle()) || cpu.cycles() >= *drain_end) break;
    }
  }
  mcu.take_uart_wire(sent);
  out.write(sent);
  std::fflush(stdout);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;

  uint32_t after_end = 0;
  for (const host::RxLine& l : rx) after_end += l.t_ms >= t_last;
  if (after_end != 0) {
    std::cerr << "dspic-run: " << after_end << " --rx lines timed at or after the stream's last row were not sent\n";
  }
  // The stack's high-water mark: the highest byte above __SP_init that is
  // no longer the power-up paint.
  uint16_t stack_bytes = 0;
  for (uint16_t a = dspic::Cpu::kRamEnd - 1; a >= map.sp_init; --a) {
    if (cpu.ram()[a - dspic::Cpu::kRamStart] != kPaint) {
      stack_bytes = static_cast<uint16_t>(a + 1 - map.sp_init);
      break;
    }
  }
  const auto counter = [&](int index) -> unsigned {
    if (map.uart_counters == 0) return 0;
    const uint8_t* p = cpu.ram() + (map.uart_counters - dspic::Cpu::kRamStart) + 2 * index;
    return unsigned{p[0]} | unsigned{p[1]} << 8;
  };
  const host::CpuBoard::Counts& n = board.counts();
  if (n.watchdog_resets != 0 && o.fault == Fault::None) {
    std::cerr << "dspic-run: the watchdog reset the part " << n.watchdog_resets
              << " times: no control cycle for its period\n";
    if (status == 0) status = 4;
  }
  if (o.fault != Fault::None && !fault_reset_seen) {
    std::cerr << "dspic-run: the fault injected was not followed by the watchdog's reset\n";
  }
  if (o.stats) {
    const double cycles = static_cast<double>(cpu.cycles());
    std::fprintf(stderr,
                 "dspic-run: %llu cycles (%.3f s of the part), %llu instructions, %llu interrupts; %.3f s wall, "
                 "%.3f s CPU: %.1f M simulated cycles/s by the wall clock (%.2fx the part's real time), "
                 "%.1f M by CPU time (%.2fx)\n",
                 static_cast<unsigned long long>(cpu.cycles()), cycles / dspic::kFcy,
                 static_cast<unsigned long long>(cpu.instructions()),
                 static_cast<unsigned long long>(cpu.interrupts_taken()), wall, cpu_s,
                 wall > 0 ? cycles / wall / 1e6 : 0.0, wall > 0 ? cycles / wall / dspic::kFcy : 0.0,
                 cpu_s > 0 ? cycles / cpu_s / 1e6 : 0.0, cpu_s > 0 ? cycles / cpu_s / dspic::kFcy : 0.0);
    std::fprintf(stderr, "dspic-run: stack high-water %u B above __SP_init 0x%04x (SPLIM 0x%04x)\n", stack_bytes,
                 map.sp_init, map.splim_init);
    std::fprintf(stderr, "dspic-run: main's loop:");
    for (size_t i = 0; i < map.loop_heads.size(); ++i) {
      std::fprintf(stderr, " 0x%06x -> 0x%06x", map.loop_back_edges[i], map.loop_heads[i]);
    }
    std::fprintf(stderr, "; Uart1's state: counters 0x%04x, ring indices 0x%04x\n", map.uart_counters, map.tx_head);
  }
  if (!o.report_path.empty()) {
    std::FILE* f = std::fopen(o.report_path.c_str(), "w");
    if (!f) {
      std::cerr << "dspic-run: cannot write " << o.report_path << "\n";
      return 2;
    }
    const auto kv = [&](const char* k, unsigned long long v) { std::fprintf(f, "%s=%llu\n", k, v); };
    kv("updates", probe.cycle_.count);
    kv("update_cycles_worst", probe.cycle_.worst);
    kv("update_cycles_mean", probe.cycle_.mean());
    kv("update_cycles_total", probe.cycle_.total);
    kv("calibration_steps", probe.finish_.count);
    kv("calibration_step_worst_cycles", probe.finish_.worst);
    kv("calibration_finish_cycles", probe.finish_.total);
    kv("background_pass_worst_cycles", probe.background_.worst);
    uint64_t handler_worst = 0, latency_worst = 0;
    for (int irq = 0; irq < 16; ++irq) {
      if (probe.handler_[irq].count == 0) continue;
      const std::string name = probe.irq_name(irq);
      std::fprintf(f, "handler_%s_count=%llu\nhandler_%s_worst_cycles=%llu\nhandler_%s_mean_cycles=%llu\n"
                      "latency_%s_worst_cycles=%llu\n",
                   name.c_str(), static_cast<unsigned long long>(probe.handler_[irq].count), name.c_str(),
                   static_cast<unsigned long long>(probe.handler_[irq].worst), name.c_str(),
                   static_cast<unsigned long long>(probe.handler_[irq].mean()), name.c_str(),
                   static_cast<unsigned long long>(probe.latency_[irq].worst));
      handler_worst = std::max<uint64_t>(handler_worst, probe.handler_[irq].worst);
      latency_worst = std::max<uint64_t>(latency_worst, probe.latency_[irq].worst);
    }
    kv("handler_worst_cycles", handler_worst);
    kv("latency_worst_cycles", latency_worst);
    kv("stack_bytes", stack_bytes);
    kv("stack_max_w15_bytes", probe.max_sp > map.sp_init ? probe.max_sp - map.sp_init : 0);
    kv("uart_rx_received", mcu.uart_rx_received());
    kv("uart_rx_overruns", mcu.uart_rx_overruns());
    kv("firmware_uart_overruns", counter(2));
    kv("firmware_rx_ring_full", counter(3));
    kv("firmware_tx_dropped", counter(4));
    kv("firmware_framing_errors", counter(0));
    kv("firmware_rx_overlong", counter(5));
    kv("firmware_rx_noise", counter(6));
    kv("software_resets", n.software_resets);
    kv("watchdog_resets", n.watchdog_resets);
    kv("trap_conflicts", n.trap_conflicts);
    kv("traps", n.traps);
    kv("nvm_operations", n.nvm_operations);
    kv("nvm_refused", n.nvm_refused);
    kv("simulated_cycles", cpu.cycles());
    kv("instructions", cpu.instructions());
    std::fprintf(f, "wall_seconds=%.3f\ncpu_seconds=%.3f\n", wall, cpu_s);
    std::fclose(f);
  }
  if (o.check_functions) {
    check.report(stderr);
    if (check.differences() != 0 && status == 0) status = 6;
  }
  if (rows_file) std::fclose(rows_file);
  if (!o.profile_path.empty()) {
    std::FILE* f = std::fopen(o.profile_path.c_str(), "w");
    if (f) {
      probe.write_profile(f);
      std::fclose(f);
    }
  }
  return status;
}
