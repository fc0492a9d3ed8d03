"""Shared pieces of the device emulators: a pseudo-terminal port with an optional
symlink, byte corruption, signal flags and stderr logging.

Plain Python 3 and the standard library only, so the emulators run anywhere.
"""

import errno
import os
import random
import signal
import sys
import tty


class Log:
    """Writes to stderr only when verbose."""

    def __init__(self, name, verbose):
        self.name = name
        self.verbose = verbose

    def __call__(self, msg):
        if self.verbose:
            sys.stderr.write('[%s] %s\n' % (self.name, msg))
            sys.stderr.flush()


def _open_raw_pty():
    """Returns (master, slave, slave_path) with the terminal in raw mode."""
    master, slave = os.openpty()
    tty.setraw(slave)
    os.set_blocking(master, False)
    return master, slave, os.ttyname(slave)


class PtyPort:
    """The device side of a serial port.

    The emulator keeps its own slave descriptor open so that the master never
    reports EIO while no client has the port open; the terminal stays raw.
    With a link path, a symlink to the slave is kept up to date and removed on
    close, as udev does when a USB adapter is unplugged.
    """

    def __init__(self, link=None):
        self.link = link
        self.master = None
        self._slave = None
        self.path = None
        self._spare = None  # a pty allocated at unplug, published at replug

    def open(self):
        if self._spare is not None:
            self.master, self._slave, self.path = self._spare
            self._spare = None
        else:
            self.master, self._slave, self.path = _open_raw_pty()
        self._publish()
        return self.path

    def _publish(self):
        """Prints the slave path as a stdout line and points the link at it."""
        if self.link:
            tmp = '%s.tmp%d' % (self.link, os.getpid())
            if os.path.lexists(tmp):
                os.unlink(tmp)
            os.symlink(self.path, tmp)
            os.replace(tmp, self.link)
        sys.stdout.write(self.path + '\n')
        sys.stdout.flush()

    def unplug(self):
        """Closes the port as an unplugged adapter would.

        The replacement pty is allocated first, so that it gets a new name.
        """
        self._spare = _open_raw_pty()
        self._close_fds()
        self._remove_link()

    def close(self):
        self._close_fds()
        if self._spare is not None:
            for fd in self._spare[:2]:
                os.close(fd)
            self._spare = None
        self._remove_link()

    def _close_fds(self):
        for fd in (self.master, self._slave):
            if fd is not None:
                try:
                    os.close(fd)
                except OSError:
                    pass
        self.master = self._slave = None

    def _remove_link(self):
        if not self.link or not os.path.islink(self.link):
            return
        try:
            if os.readlink(self.link) == self.path:
                os.unlink(self.link)
        except OSError:
            pass

    def is_open(self):
        return self.master is not None

    def read(self, size=4096):
        """Returns the bytes the client sent, b'' if none."""
        try:
            return os.read(self.master, size)
        except OSError as e:
            if e.errno in (errno.EAGAIN, errno.EIO):
                return b''
            raise

    def write(self, data):
        """Writes what the terminal takes now; returns the number of bytes."""
        try:
            return os.write(self.master, data)
        except OSError as e:
            if e.errno in (errno.EAGAIN, errno.EIO):
                return 0
            raise


class OutputQueue:
    """Bytes waiting for the port, written without blocking."""

    def __init__(self):
        self.data = bytearray()

    def push(self, data):
        self.data += data

    def pending(self):
        return len(self.data)

    def clear(self):
        self.data = bytearray()

    def flush_to(self, port):
        if self.data and port.is_open():
            n = port.write(bytes(self.data[:65536]))
            del self.data[:n]


class Corruptor:
    """Replaces each byte with a different random byte with probability p."""

    def __init__(self, probability, seed=None):
        self.p = probability
        self.rng = random.Random(seed)
        self.flipped = 0

    def apply(self, data):
        if self.p <= 0:
            return data
        out = bytearray(data)
        for i in range(len(out)):
            if self.rng.random() < self.p:
                out[i] ^= self.rng.randint(1, 255)
                self.flipped += 1
        return bytes(out)


class SignalFlags:
    """SIGTERM/SIGINT ask the main loop to stop; SIGUSR1/SIGUSR2 are counted."""

    def __init__(self):
        self.stop = False
        self.usr1 = 0
        self.usr2 = 0
        signal.signal(signal.SIGTERM, self._on_stop)
        signal.signal(signal.SIGINT, self._on_stop)
        signal.signal(signal.SIGUSR1, self._on_usr1)
        signal.signal(signal.SIGUSR2, self._on_usr2)

    def _on_stop(self, signum, frame):
        self.stop = True

    def _on_usr1(self, signum, frame):
        self.usr1 += 1

    def _on_usr2(self, signum, frame):
        self.usr2 += 1

    def take_usr1(self):
        n, self.usr1 = self.usr1, 0
        return n

    def take_usr2(self):
        n, self.usr2 = self.usr2, 0
        return n
