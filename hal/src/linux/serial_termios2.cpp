// Only <asm/termbits.h> here: it defines a struct termios of its own that clashes with <termios.h>.
#include <asm/termbits.h>
#include <sys/ioctl.h>

#include <cerrno>

#include "strata/hal/linux/termios2_baud.hpp"

namespace strata::hal::linux_backend {

int set_tty_baud(int fd, std::uint32_t baud) {
  termios2 tio{};
  if (::ioctl(fd, TCGETS2, &tio) < 0) return errno;
  // BOTHER in both the output and the input (CIBAUD) speed fields: the rates come from c_ospeed and
  // c_ispeed instead of the Bxxx table.
  tio.c_cflag &= ~static_cast<tcflag_t>(CBAUD | (CBAUD << IBSHIFT));
  tio.c_cflag |= static_cast<tcflag_t>(BOTHER | (BOTHER << IBSHIFT));
  tio.c_ospeed = baud;
  tio.c_ispeed = baud;
  if (::ioctl(fd, TCSETS2, &tio) < 0) return errno;
  return 0;
}

int get_tty_baud(int fd, std::uint32_t& baud) {
  termios2 tio{};
  if (::ioctl(fd, TCGETS2, &tio) < 0) return errno;
  baud = tio.c_ospeed;
  return 0;
}

}  // namespace strata::hal::linux_backend
