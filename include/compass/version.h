// The firmware's version: GET,VERSION's first field (the second is the
// settings' layout, persistence.h). 0.x until an image has run on a
// dsPIC30F4012; raised with any change a user of the line can see.
#pragma once

namespace compass {

constexpr char kFirmwareVersion[] = "0.10.0";

}  // namespace compass
