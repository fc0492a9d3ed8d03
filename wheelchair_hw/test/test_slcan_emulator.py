"""Tests of scripts/slcan_emulator over its pseudo-terminal."""

import math
import os
import select
import shutil
import signal
import struct
import subprocess
import tempfile
import time
import unittest

import serial

HERE = os.path.dirname(os.path.abspath(__file__))
EMULATOR = os.path.join(HERE, '..', 'scripts', 'slcan_emulator')
PYTHON = '/usr/bin/python3'
BELL = '\a'


# ------------------------------------------------------------ the reader

def parse_frame(token):
    """'t1814DDDDDDDD' -> (id, extended, data), None if malformed."""
    try:
        if token[0] == 't':
            can_id, dlc, rest = int(token[1:4], 16), int(token[4]), token[5:]
            extended = False
        elif token[0] == 'T':
            can_id, dlc, rest = int(token[1:9], 16), int(token[9]), token[10:]
            extended = True
        else:
            return None
        if len(rest) < 2 * dlc:
            return None
        return can_id, extended, bytes.fromhex(rest[:2 * dlc])
    except (ValueError, IndexError):
        return None


class SlcanClient:
    """Splits the adapter's output into answers and received frames."""

    def __init__(self, path):
        self.port = serial.Serial(path, 115200, timeout=0.05)
        self.buf = ''
        self.answers = []
        self.frames = []   # (arrival time, id, extended, data)
        self.bad_tokens = 0

    def close(self):
        self.port.close()

    def pump(self, duration=0.0):
        deadline = time.monotonic() + duration
        while True:
            data = self.port.read(max(1, self.port.in_waiting))
            self._split(data.decode('latin-1'), time.monotonic())
            if time.monotonic() >= deadline:
                return

    def _split(self, text, now):
        self.buf += text
        while True:
            ends = [i for i in (self.buf.find('\r'), self.buf.find(BELL)) if i >= 0]
            if not ends:
                return
            end = min(ends)
            token, terminator = self.buf[:end], self.buf[end]
            self.buf = self.buf[end + 1:]
            if terminator == BELL:
                self.answers.append(BELL)
            elif token[:1] in ('t', 'T', 'r', 'R') and len(token) > 1:
                frame = parse_frame(token)
                if frame is None:
                    self.bad_tokens += 1
                else:
                    self.frames.append((now,) + frame)
            else:
                self.answers.append(token + '\r')

    def command(self, text, timeout=1.0):
        """Sends one command and returns its answer ('\\r', '\\a', 'V1013\\r', ...)."""
        self.answers = []
        self.port.write(text.encode('latin-1') + b'\r')
        deadline = time.monotonic() + timeout
        while not self.answers and time.monotonic() < deadline:
            self.pump()
        if not self.answers:
            raise AssertionError('no answer to %r' % text)
        return self.answers.pop(0)

    def open_channel(self):
        assert self.command('S6') == '\r'
        assert self.command('O') == '\r'

    def counts(self, can_id):
        return [(t, d) for t, i, _, d in self.frames if i == can_id]


def velocity_frame(left, right):
    raw = struct.pack('<hh', int(round(left * 1000)), int(round(right * 1000)))
    return 't2014' + raw.hex().upper()


def counter(data, bits=32):
    return int.from_bytes(data[:bits // 8], 'little', signed=True)


# ------------------------------------------------------------ harness

class EmulatorTest(unittest.TestCase):

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix='slcan_emu_')
        self.procs = []
        self.clients = []

    def tearDown(self):
        for c in self.clients:
            c.close()
        for p in self.procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
            self.assertEqual(p.wait(timeout=5), 0)
            p.stdout.close()
            p.stderr.close()
        shutil.rmtree(self.tmp, ignore_errors=True)

    def start(self, *args):
        p = subprocess.Popen([PYTHON, EMULATOR] + list(args),
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.procs.append(p)
        ready, _, _ = select.select([p.stdout], [], [], 5.0)
        self.assertTrue(ready, 'emulator printed no path')
        return p, p.stdout.readline().decode().strip()

    def connect(self, *args):
        proc, path = self.start(*args)
        client = SlcanClient(path)
        self.clients.append(client)
        return proc, client

    def drive(self, client, left, right, duration, period=0.1):
        """Repeats a velocity command, as a driver does, collecting frames."""
        end = time.monotonic() + duration
        while time.monotonic() < end:
            self.assertEqual(client.command(velocity_frame(left, right)), 'z\r')
            client.pump(period)


# ------------------------------------------------------------ tests

class TestProtocol(EmulatorTest):

    def test_open_sequence_and_acks(self):
        _, c = self.connect()
        self.assertEqual(c.command('V'), 'V1013\r')
        self.assertTrue(c.command('v').startswith('v'))
        self.assertTrue(c.command('N').startswith('N'))
        self.assertEqual(c.command('F'), BELL)            # closed
        self.assertEqual(c.command('t2010'), BELL)        # closed
        self.assertEqual(c.command('S9'), BELL)
        self.assertEqual(c.command('S6'), '\r')
        self.assertEqual(c.command('s031C'), '\r')
        self.assertEqual(c.command('O'), '\r')
        self.assertEqual(c.command('O'), BELL)            # already open
        self.assertEqual(c.command('S4'), BELL)           # open
        self.assertEqual(c.command('F'), 'F00\r')
        self.assertEqual(c.command('t1232AABB'), 'z\r')
        self.assertEqual(c.command('T123456781AA'), 'Z\r')
        self.assertEqual(c.command('r1230'), 'z\r')
        self.assertEqual(c.command('R000000010'), 'Z\r')
        self.assertEqual(c.command('C'), '\r')
        self.assertEqual(c.command('C'), BELL)            # already closed

    def test_frames_only_while_open(self):
        _, c = self.connect()
        c.pump(0.2)
        self.assertEqual(c.frames, [])
        c.open_channel()
        c.pump(0.3)
        ids = set(f[1] for f in c.frames)
        self.assertEqual(ids, {0x181, 0x182})
        n = len(c.counts(0x181))
        self.assertAlmostEqual(n, 15, delta=4)            # 50 Hz for 0.3 s
        self.assertEqual(c.command('C'), '\r')
        c.pump(0.1)
        c.frames = []
        c.pump(0.2)
        self.assertEqual(c.frames, [])

    def test_listen_only_refuses_transmit(self):
        _, c = self.connect()
        self.assertEqual(c.command('L'), '\r')
        self.assertEqual(c.command(velocity_frame(1, 1)), BELL)
        c.pump(0.1)
        self.assertTrue(c.frames)

    def test_timestamps(self):
        _, c = self.connect()
        self.assertEqual(c.command('Z1'), '\r')
        c.open_channel()
        c.port.timeout = 0.2
        raw = c.port.read(200).decode('ascii')
        line = [t for t in raw.split('\r') if t.startswith('t181')][0]
        self.assertEqual(len(line), 1 + 3 + 1 + 8 + 4)

    def test_garbage_gets_nacks(self):
        proc, c = self.connect()
        c.open_channel()
        for bad in ('t12', 't1239', 'tXYZ0', 't2014E8', 't800000', 'T1234567', 'x', 'O1',
                    'S', 'T2000000001', 't20100', '\xff\xfe', 'Z2', 'F1', 'q' * 60):
            self.assertEqual(c.command(bad), BELL, bad)
        c.port.write(bytes(range(256)) * 4 + b'\r')     # a CR ends the junk line
        c.pump(0.2)
        self.assertIsNone(proc.poll())
        self.assertEqual(c.command('V'), 'V1013\r')
        self.assertEqual(c.command('F'), 'F00\r')


class TestMotorController(EmulatorTest):

    def rate(self, samples, bits=32):
        """Ticks per second from the first and last of (time, data) samples."""
        (t0, d0), (t1, d1) = samples[0], samples[-1]
        return (counter(d1, bits) - counter(d0, bits)) / (t1 - t0)

    def test_command_changes_the_count_rate(self):
        _, c = self.connect()
        c.open_channel()
        self.drive(c, 1.0, -0.5, 0.4)                     # let the lag settle
        c.frames = []
        self.drive(c, 1.0, -0.5, 1.0)
        expected = 4096 / (2 * math.pi)                   # ticks/s at 1 rad/s
        self.assertAlmostEqual(self.rate(c.counts(0x181)), expected, delta=0.05 * expected)
        self.assertAlmostEqual(self.rate(c.counts(0x182)), -0.5 * expected,
                               delta=0.05 * expected)
        for _, data in c.counts(0x181):
            self.assertEqual(len(data), 4)

    def test_ticks_per_rev(self):
        _, c = self.connect('--ticks-per-rev', '1000', '--lag-s', '0')
        c.open_channel()
        self.drive(c, 2 * math.pi, 0.0, 1.0)
        self.assertAlmostEqual(self.rate(c.counts(0x181)[2:]), 1000, delta=50)
        self.assertEqual(counter(c.counts(0x182)[-1][1]), 0)

    def test_16_bit_counters_wrap(self):
        _, c = self.connect('--counter-bits', '16', '--ticks-per-rev', '400000', '--lag-s', '0')
        c.open_channel()
        self.drive(c, 2.0, 0.0, 1.2)                      # ~127000 ticks/s
        values = [counter(d, 16) for _, d in c.counts(0x181)]
        self.assertTrue(all(len(d) == 2 for _, d in c.counts(0x181)))
        wraps = sum(1 for a, b in zip(values, values[1:]) if b < a)
        self.assertGreaterEqual(wraps, 1)
        unwrapped = sum((b - a) % 65536 for a, b in zip(values, values[1:]))
        t = c.counts(0x181)
        expected = 2.0 * 400000 / (2 * math.pi) * (t[-1][0] - t[0][0])
        self.assertAlmostEqual(unwrapped, expected, delta=0.1 * expected)

    def test_watchdog_stops_the_wheels(self):
        _, c = self.connect('--lag-s', '0.02')
        c.open_channel()
        self.assertEqual(c.command(velocity_frame(3.0, 3.0)), 'z\r')
        sent = time.monotonic()
        c.pump(1.0)
        samples = c.counts(0x181)
        moving = [s for s in samples if 0.05 < s[0] - sent < 0.2]
        stopped = [s for s in samples if s[0] - sent > 0.5]
        self.assertGreater(self.rate(moving), 1000)
        self.assertEqual(self.rate(stopped), 0)
        # The last change of count lies after the 0.25 s watchdog (less the 0.02 s lag) and before
        # the stopped window. Measured here, across a pipe, from a Python emulator: on a loaded
        # two-core machine it was 0.42 s once, so the window is not tighter than that.
        changes = [b[0] - sent for a, b in zip(samples, samples[1:]) if a[1] != b[1]]
        self.assertGreater(changes[-1], 0.2)
        self.assertLess(changes[-1], 0.5)

    def test_watchdog_off(self):
        _, c = self.connect('--watchdog-s', '0')
        c.open_channel()
        self.assertEqual(c.command(velocity_frame(1.0, 1.0)), 'z\r')
        c.pump(0.8)
        self.assertGreater(self.rate(c.counts(0x181)[-10:]), 500)

    def test_signal_map_file(self):
        path = os.path.join(self.tmp, 'signals.yaml')
        with open(path, 'w') as f:
            f.write('signals:\n'
                    '  left_encoder: {id: 0x18FF0001, extended: true, offset: 0, size: 4,'
                    ' endian: big, signed: true, scale: 1}\n'
                    '  right_encoder: {id: 0x18FF0001, extended: true, offset: 4, size: 4,'
                    ' endian: big, signed: true, scale: 1}\n'
                    '  left_velocity_cmd: {id: 0x300, offset: 0, size: 2, scale: 0.01}\n'
                    '  right_velocity_cmd: {id: 0x301, offset: 0, size: 2, scale: 0.01}\n')
        _, c = self.connect('--signals', path, '--lag-s', '0')
        c.open_channel()
        end = time.monotonic() + 0.6
        while time.monotonic() < end:
            self.assertEqual(c.command('t3002%04X' % 0x6400), 'z\r')   # 100 * 0.01 rad/s, LE
            self.assertEqual(c.command('t3012%04X' % 0x9CFF), 'z\r')   # -100 * 0.01 rad/s
            c.pump(0.1)
        frames = [f for f in c.frames if f[1] == 0x18FF0001]
        self.assertTrue(frames and all(f[2] for f in frames))
        left, right = struct.unpack('>ii', frames[-1][3])
        self.assertGreater(left, 0)
        self.assertLess(right, 0)

    def test_bad_signal_map_names_the_key(self):
        path = os.path.join(self.tmp, 'bad.yaml')
        with open(path, 'w') as f:
            f.write('signals:\n  left_encoder: {id: 0x181, offset: 0}\n')
        p = subprocess.run([PYTHON, EMULATOR, '--signals', path], capture_output=True, timeout=10)
        self.assertEqual(p.returncode, 2)
        self.assertIn(path.encode(), p.stderr)
        self.assertIn(b'size', p.stderr)


class TestFaults(EmulatorTest):

    def test_bus_off_until_reopened(self):
        _, c = self.connect('--bus-off-after', '10')
        c.open_channel()
        c.pump(0.4)
        self.assertEqual(len(c.frames), 10)
        flags = int(c.command('F')[1:3], 16)
        self.assertTrue(flags & 0x80)
        self.assertEqual(c.command(velocity_frame(1, 1)), BELL)
        self.assertEqual(c.command('C'), '\r')
        self.assertEqual(c.command('O'), '\r')
        self.assertEqual(c.command('F'), 'F00\r')
        c.frames = []
        c.pump(0.2)
        self.assertGreater(len(c.frames), 4)

    def test_corruption(self):
        _, c = self.connect('--corrupt', '0.01', '--rate-hz', '500')
        c.open_channel()
        c.pump(1.0)
        good = len(c.frames)
        self.assertGreater(good, 500)
        # 14 bytes a line: about 13% of the lines carry a flipped byte
        self.assertGreater(c.bad_tokens + (1000 - good), 0)

    def test_sigterm_removes_the_link(self):
        link = os.path.join(self.tmp, 'slcan')
        proc, path = self.start('--link', link)
        self.assertEqual(os.readlink(link), path)
        proc.send_signal(signal.SIGTERM)
        self.assertEqual(proc.wait(timeout=5), 0)
        self.assertFalse(os.path.lexists(link))


if __name__ == '__main__':
    unittest.main()
