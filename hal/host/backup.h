// A settings backup (compass-tool backup: JSON with the unit's GET,ALL
// answers, its firmware and its settings layout) made into Settings, as
// a restore would make them: each answer sent as the SET that gives it,
// through the firmware's own command code, onto the factory settings.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "compass/settings.h"

namespace host {

struct Backup {
  std::string firmware;
  int layout = -1;
  std::vector<std::string> answers;  // "DIP,66.00", "SENT,RAW,20", ...
};

// Throws std::runtime_error "FILE: reason" for a file that is not a backup.
Backup read_backup(const std::string& path);

// The settings the backup's answers give, or a runtime_error naming the
// first answer refused (or of another layout than this firmware's).
compass::Settings settings_from_backup(const Backup& backup);

}  // namespace host
