// The firmware's command table (setting_table.h) as JSON, for compass-tool
// and its commissioning page: each setting's name, selector words, kind,
// decimals and range as the firmware's SET holds them. tools/web/
// command_table.json is this program's output, committed so that the tool
// runs without a build; ctest Tool.CommandTableIsTheFirmwares fails when
// they differ.
//
//   command-table-dump > tools/web/command_table.json
#include <cstdio>
#include <string>

#include "compass/persistence.h"
#include "compass/setting_table.h"

namespace {

const char* kind_name(compass::ValueKind k) {
  using compass::ValueKind;
  switch (k) {
    case ValueKind::kInteger: return "number";
    case ValueKind::kMode: return "mode";
    case ValueKind::kVariation: return "variation";
    case ValueKind::kBaud: return "baud";
    case ValueKind::kSpeed: return "speed";
    case ValueKind::kCalData: return "caldata";
    case ValueKind::kCalStatus: return "calstatus";
    case ValueKind::kResetCause: return "resetcause";
    case ValueKind::kVersion: return "version";
    case ValueKind::kAlarms: return "alarms";
    case ValueKind::kAccuracy: return "accuracy";
    case ValueKind::kAlerts: return "alerts";
  }
  return "?";
}

// The words a value of these kinds may be, as commands.cpp reads them.
const char* kind_words(compass::ValueKind k) {
  using compass::ValueKind;
  switch (k) {
    case ValueKind::kMode: return "[\"RAW\", \"PAPER\", \"VECTOR\"]";
    case ValueKind::kBaud: return "[\"4800\", \"38400\"]";
    case ValueKind::kVariation: return "[\"NONE\"]";
    case ValueKind::kSpeed: return "[\"AUTO\"]";
    case ValueKind::kCalData: return "[\"NONE\"]";
    case ValueKind::kAlerts: return "[\"ALR\", \"BAM\"]";
    default: return "[]";
  }
}

// A scaled integer with `decimals` places, as the firmware writes it.
std::string scaled(long v, unsigned decimals) {
  std::string s = std::to_string(v < 0 ? -v : v);
  if (decimals > 0) {
    while (s.size() <= decimals) s = "0" + s;
    s.insert(s.size() - decimals, ".");
  }
  return (v < 0 ? "-" : "") + s;
}

}  // namespace

int main() {
  uint8_t count = 0;
  const compass::SettingRow* rows = compass::setting_rows(count);
  std::printf("{\n \"layout\": %u,\n \"settings\": [\n", unsigned{compass::kSettingsLayoutVersion});
  for (uint8_t i = 0; i < count; ++i) {
    const compass::SettingRow& r = rows[i];
    std::string which = "[";
    if (r.selector != compass::Selector::kNone) {
      for (uint8_t k = 0; k < compass::selector_size(r.selector); ++k) {
        const char* w = compass::selector_word(r.selector, k);
        which += std::string(k ? ", " : "") + "\"" + (w ? std::string(w) : std::to_string(k)) + "\"";
      }
    }
    which += "]";
    const bool ranged = r.kind == compass::ValueKind::kInteger || r.kind == compass::ValueKind::kVariation ||
                        r.kind == compass::ValueKind::kSpeed;
    std::printf("  {\"name\": \"%s\", \"which\": %s, \"kind\": \"%s\", \"words\": %s, \"decimals\": %u", r.name,
                which.c_str(), kind_name(r.kind), kind_words(r.kind), unsigned{r.decimals});
    if (ranged) {
      std::printf(", \"lo\": \"%s\", \"hi\": \"%s\"", scaled(r.lo, r.decimals).c_str(),
                  scaled(static_cast<long>(r.hi), r.decimals).c_str());
    }
    std::printf(", \"calibrating\": %s, \"installation\": %s, \"runtime\": %s, \"get_only\": %s}%s\n",
                (r.flags & compass::kRefusedWhileCalibrating) ? "true" : "false",
                (r.flags & compass::kInstallation) ? "true" : "false",
                (r.flags & compass::kRuntime) ? "true" : "false", (r.flags & compass::kGetOnly) ? "true" : "false",
                i + 1 < count ? "," : "");
  }
  std::printf(" ]\n}\n");
  return 0;
}
