#include "backup.h"

#include <cctype>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "compass/commands.h"
#include "compass/nmea.h"
#include "compass/persistence.h"

namespace host {
namespace {

// The JSON a backup is: an object of strings, a number and an array of
// strings without escapes (NMEA text has no quote or backslash).
class Json {
 public:
  Json(const std::string& text, const std::string& name) : s_(text), name_(name) {}
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error(name_ + ": not a backup: " + why);
  }
  void space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool take(char c) {
    space();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!take(c)) fail(std::string("'") + c + "' expected at byte " + std::to_string(i_));
  }
  std::string string() {
    expect('"');
    const size_t end = s_.find('"', i_);
    if (end == std::string::npos) fail("an unended string");
    std::string v = s_.substr(i_, end - i_);
    if (v.find('\\') != std::string::npos) fail("an escape in \"" + v + "\"");
    i_ = end + 1;
    return v;
  }
  int number() {
    space();
    size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(s_.substr(i_), &used);
    } catch (const std::exception&) {
      fail("a number expected at byte " + std::to_string(i_));
    }
    i_ += used;
    return v;
  }

 private:
  const std::string& s_;
  const std::string& name_;
  size_t i_ = 0;
};

}  // namespace

Backup read_backup(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  Json j(text, path);
  Backup b;
  bool have_answers = false;
  j.expect('{');
  if (!j.take('}')) {
    do {
      const std::string key = j.string();
      j.expect(':');
      if (key == "layout") {
        b.layout = j.number();
      } else if (key == "answers") {
        have_answers = true;
        j.expect('[');
        if (!j.take(']')) {
          do b.answers.push_back(j.string());
          while (j.take(','));
          j.expect(']');
        }
      } else {
        const std::string v = j.string();
        if (key == "firmware") b.firmware = v;
      }
    } while (j.take(','));
    j.expect('}');
  }
  if (b.layout < 0) j.fail("no layout");
  if (!have_answers) j.fail("no answers");
  return b;
}

compass::Settings settings_from_backup(const Backup& backup) {
  if (backup.layout != compass::kSettingsLayoutVersion) {
    throw std::runtime_error("the backup is of settings layout " + std::to_string(backup.layout) +
                             ", this firmware's is " + std::to_string(compass::kSettingsLayoutVersion));
  }
  compass::Settings s = compass::kDefaultSettings;
  compass::Variation variation;
  compass::ShipSpeed speed;
  compass::Utc utc;
  compass::Protection protection;
  // The line as the backup's BAUD opens it, so that the bandwidth it
  // allows is the one the unit had.
  uint16_t baud = static_cast<uint16_t>(s.baud);
  for (const std::string& a : backup.answers) {
    if (a.rfind("BAUD,", 0) == 0) baud = static_cast<uint16_t>(std::stoul(a.substr(5)));
  }
  auto send = [&](const std::string& body) {
    const std::string line = "$" + body + "*" + [&] {
      char hex[3];
      std::snprintf(hex, sizeof hex, "%02X", compass::nmea::checksum(body.data(), body.data() + body.size()));
      return std::string(hex);
    }();
    compass::CommandContext c{s,     variation, speed, utc, protection, false, compass::port::ResetCause::kPowerOn,
                              0,     0,         0,     baud, compass::ShipSentenceResult{}};
    compass::nmea::SentenceBuilder reply;
    compass::handle_line(line.data(), static_cast<uint8_t>(line.size()), c, reply);
    return std::string(reply.data(), reply.size());
  };
  send("PKMZC,UNLOCK");
  // A SET the bandwidth or the slots refuse before another makes room is
  // tried again after the rest, as compass-tool restore does.
  std::vector<std::string> waiting;
  for (const std::string& a : backup.answers) {
    const size_t comma = a.find(',');
    const std::string name = a.substr(0, comma);
    std::string body = "PKMZC,SET," + a;
    if (name == "VAR") {  // VAR,<deg>,HAND or VAR,,NONE: the stored value
      const size_t second = a.find(',', comma + 1);
      const std::string source = second == std::string::npos ? "" : a.substr(second + 1);
      body = "PKMZC,SET,VAR," + (source == "HAND" ? a.substr(comma + 1, second - comma - 1) : std::string("NONE"));
    } else if (a == "CALDATA,NONE") {
      continue;  // the factory settings are uncalibrated
    }
    waiting.push_back(body);
  }
  while (!waiting.empty()) {
    std::vector<std::string> refused;
    std::string last;
    for (const std::string& body : waiting) {
      const std::string reply = send(body);
      if (reply.find(",ERR,") != std::string::npos) {
        refused.push_back(body);
        last = reply.substr(0, reply.find('*'));
      }
    }
    if (refused.size() == waiting.size()) {
      throw std::runtime_error("the backup's $" + refused.front() + " is refused: " + last);
    }
    waiting = refused;
  }
  return s;
}

}  // namespace host
