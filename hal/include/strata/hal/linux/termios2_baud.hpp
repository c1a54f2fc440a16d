#pragma once
// Arbitrary UART baud rates (256000 for the RPLIDAR A2, 921600, ...) through termios2/BOTHER. Kept
// apart from <termios.h> users because <asm/termbits.h> redefines struct termios.
#include <cstdint>

namespace strata::hal::linux_backend {

// Sets input and output rate of a tty to exactly baud. Returns 0, or the errno of the failing ioctl.
int set_tty_baud(int fd, std::uint32_t baud);
// Reads the output rate back. Returns 0, or the errno of the failing ioctl.
int get_tty_baud(int fd, std::uint32_t& baud);

}  // namespace strata::hal::linux_backend
