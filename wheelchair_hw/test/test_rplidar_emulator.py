"""Tests of scripts/rplidar_emulator over its pseudo-terminal.

The decoding here is an independent reader written from the protocol
description, not the emulator's own code.
"""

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
EMULATOR = os.path.join(HERE, '..', 'scripts', 'rplidar_emulator')
PYTHON = '/usr/bin/python3'


# ------------------------------------------------------------ the reader

def request(cmd, payload=None):
    if payload is None:
        return bytes([0xA5, cmd])
    packet = bytes([0xA5, cmd, len(payload)]) + payload
    checksum = 0
    for b in packet:
        checksum ^= b
    return packet + bytes([checksum])


def read_exact(port, n, timeout=3.0):
    data = bytearray()
    deadline = time.monotonic() + timeout
    while len(data) < n and time.monotonic() < deadline:
        data += port.read(n - len(data))
    return bytes(data)


def read_descriptor(port):
    """Skips to 0xA5 0x5A and returns (length, send_mode, data_type)."""
    window = b''
    deadline = time.monotonic() + 3.0
    while time.monotonic() < deadline:
        b = port.read(1)
        window = (window + b)[-2:]
        if window == b'\xa5\x5a':
            rest = read_exact(port, 5)
            word, data_type = struct.unpack('<IB', rest)
            return word & 0x3FFFFFFF, word >> 30, data_type
    raise AssertionError('no response descriptor')


def ask(port, cmd, payload=None):
    port.write(request(cmd, payload))
    length, mode, data_type = read_descriptor(port)
    return length, mode, data_type, read_exact(port, length)


def decode_node(b):
    start, inverse, check = b[0] & 1, (b[0] >> 1) & 1, b[1] & 1
    if start == inverse or check != 1:
        return None
    angle_cw = (struct.unpack_from('<H', b, 1)[0] >> 1) / 64.0
    mm = struct.unpack_from('<H', b, 3)[0] / 4.0
    return bool(start), b[0] >> 2, angle_cw, mm


def capsule_checksum_ok(packet):
    if packet[0] >> 4 != 0xA or packet[1] >> 4 != 0x5:
        return False
    checksum = 0
    for b in packet[2:]:
        checksum ^= b
    return checksum == ((packet[0] & 0xF) | ((packet[1] & 0xF) << 4))


def capsule_start(packet):
    word = struct.unpack_from('<H', packet, 2)[0]
    return (word & 0x7FFF) / 64.0, bool(word & 0x8000)


def legacy_distances(packet):
    out = []
    for j in range(16):
        d1, d2, _ = struct.unpack_from('<HHB', packet, 4 + 5 * j)
        out += [(d1 & 0xFFFC) / 4.0, (d2 & 0xFFFC) / 4.0]
    return out


def dense_distances(packet):
    return [float(d) for d in struct.unpack_from('<40H', packet, 4)]


def _vbs(code):
    """Variable bit scale of ultra capsules -> (mm, shift)."""
    for first_code, first_value, shift in ((3328, 16384, 4), (1792, 4096, 3),
                                           (1280, 2048, 2), (512, 512, 1)):
        if code >= first_code:
            return first_value + ((code - first_code) << shift), shift
    return code, 0


def _signed10(v):
    return v - 1024 if v & 0x200 else v


def ultra_distances(packet, next_packet):
    words = list(struct.unpack_from('<32I', packet, 4))
    words.append(struct.unpack_from('<I', next_packet, 4)[0])
    out = []
    for j in range(32):
        major, shift = _vbs(words[j] & 0xFFF)
        major_next, shift_next = _vbs(words[j + 1] & 0xFFF)
        base1, shift1 = (major, shift) if major or not major_next else (major_next, shift_next)
        out.append(float(major))
        for p, base, sh in (((words[j] >> 12) & 0x3FF, base1, shift1),
                            ((words[j] >> 22) & 0x3FF, major_next, shift_next)):
            p = _signed10(p)
            out.append(0.0 if p in (511, -512) else float(base + (p << sh)))
    return out


def sdk_ultra_offset(mm):
    """Degrees to subtract from an ultra sample's angle (Slamtec SDK's model)."""
    if mm * 4 < 200:
        return 7.5
    k2 = 98361 // int(mm * 4)
    return math.degrees(8.0 * math.pi / 180.0 - (k2 * 64 + k2 ** 3 // 98304) / 65536.0)


def capsule_points(packets, samples, distances, offset=lambda mm: 0.0):
    """[(ccw_deg, m)] of all capsules but the last (it needs the next start)."""
    points = []
    for i in range(len(packets) - 1):
        start, _ = capsule_start(packets[i])
        diff = (capsule_start(packets[i + 1])[0] - start) % 360.0
        dists = distances(packets[i], packets[i + 1])
        for k in range(samples):
            cw = (start + diff * k / samples - offset(dists[k])) % 360.0
            points.append(((360.0 - cw) % 360.0, dists[k] / 1000.0))
    return points


def on_room_walls(ccw_deg, r, tol=0.03):
    a = math.radians(ccw_deg)
    x, y = abs(r * math.cos(a)), abs(r * math.sin(a))
    on_end = abs(x - 10.0) < tol and y < 4.0 + tol
    on_side = abs(y - 4.0) < tol and x < 10.0 + tol
    return on_end or on_side


def angle_diff(a, b):
    return abs((a - b + 180.0) % 360.0 - 180.0)


# ------------------------------------------------------------ harness

class Emulator:
    """The emulator as a child process; .path is the first stdout line."""

    def __init__(self, *args):
        self.proc = subprocess.Popen([PYTHON, EMULATOR] + list(args),
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.path = self.read_line()

    def read_line(self, timeout=5.0):
        ready, _, _ = select.select([self.proc.stdout], [], [], timeout)
        if not ready:
            raise AssertionError('emulator printed no path')
        return self.proc.stdout.readline().decode().strip()

    def open(self, path=None):
        return serial.Serial(path or self.path, 256000, timeout=0.5)

    def signal(self, signum):
        self.proc.send_signal(signum)

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        rc = self.proc.wait(timeout=5)
        self.proc.stdout.close()
        self.proc.stderr.close()
        return rc


class EmulatorTest(unittest.TestCase):

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix='rplidar_emu_')
        self.emulators = []
        self.ports = []

    def tearDown(self):
        for port in self.ports:
            try:
                port.close()
            except Exception:
                pass
        for emu in self.emulators:
            self.assertEqual(emu.stop(), 0)
        shutil.rmtree(self.tmp, ignore_errors=True)

    def start(self, *args):
        emu = Emulator(*args)
        self.emulators.append(emu)
        return emu

    def connect(self, *args):
        emu = self.start(*args)
        port = emu.open()
        self.ports.append(port)
        return emu, port

    def write_scan_file(self):
        """Irregular CCW angles and ranges with sub-millimetre parts."""
        points = [(i * 1.0 + 0.3, 0.5 + 0.0137 * i) for i in range(360)]
        points[10] = (10.123, 2.2222)
        points[20] = (20.987, 0.0)  # invalid
        path = os.path.join(self.tmp, 'scan.txt')
        with open(path, 'w') as f:
            f.write('# angle_deg_ccw range_m\n')
            for angle, rng in points:
                f.write('%.6f %.6f\n' % (angle, rng))
        return path, points


# ------------------------------------------------------------ tests

class TestAnswers(EmulatorTest):

    def test_get_info(self):
        _, port = self.connect('--model', 'A3')
        length, mode, data_type, data = ask(port, 0x50)
        self.assertEqual((length, mode, data_type), (20, 0, 0x04))
        model, minor, major, hardware = struct.unpack_from('<BBBB', data)
        self.assertEqual(model >> 4, 3)
        self.assertGreaterEqual(major, 1)
        self.assertEqual(len(data[4:]), 16)

    def test_get_health_and_samplerate(self):
        _, port = self.connect('--model', 'A2M8')
        self.assertEqual(ask(port, 0x52), (3, 0, 0x06, b'\x00\x00\x00'))
        length, mode, data_type, data = ask(port, 0x59)
        self.assertEqual((length, mode, data_type), (4, 0, 0x15))
        standard, express = struct.unpack('<HH', data)
        self.assertEqual((standard, express), (500, 250))

    def test_lidar_conf_describes_scan_modes(self):
        _, port = self.connect('--model', 'A3')

        def conf(conf_type, mode=None):
            payload = struct.pack('<I', conf_type)
            if mode is not None:
                payload += struct.pack('<H', mode)
            length, send_mode, data_type, data = ask(port, 0x84, payload)
            self.assertEqual((send_mode, data_type), (0, 0x20))
            self.assertEqual(struct.unpack_from('<I', data)[0], conf_type)
            return data[4:]

        count = struct.unpack('<H', conf(0x70))[0]
        typical = struct.unpack('<H', conf(0x7C))[0]
        self.assertEqual(count, 5)
        self.assertLess(typical, count)
        names = [conf(0x7F, m).rstrip(b'\0').decode() for m in range(count)]
        self.assertEqual(names[0], 'Standard')
        ans_types = [conf(0x75, m)[0] for m in range(count)]
        self.assertEqual(ans_types[:3], [0x81, 0x82, 0x84])
        us = struct.unpack('<I', conf(0x71, 2))[0] / 256.0
        self.assertAlmostEqual(us, 62.5)
        max_m = struct.unpack('<I', conf(0x74, 2))[0] / 256.0
        self.assertAlmostEqual(max_m, 25.0)

    def test_bad_checksum_is_ignored(self):
        _, port = self.connect()
        bad = bytearray(request(0x84, struct.pack('<I', 0x70)))
        bad[-1] ^= 0xFF
        port.write(bytes(bad))
        self.assertEqual(port.read(7), b'')
        self.assertEqual(ask(port, 0x52)[3], b'\x00\x00\x00')

    def test_health_error_until_reset(self):
        _, port = self.connect('--health-error')
        status, code = struct.unpack('<BH', ask(port, 0x52)[3])
        self.assertEqual((status, code), (2, 2))
        port.write(request(0x20))  # protection stop: ignored
        self.assertEqual(port.read(7), b'')
        port.write(request(0x40))
        time.sleep(0.1)
        banner = port.read(200)
        self.assertIn(b'RP LIDAR', banner)
        self.assertEqual(ask(port, 0x52)[3], b'\x00\x00\x00')

    def test_motor_gate(self):
        _, port = self.connect('--model', 'A3', '--motor-gate')
        port.write(request(0x20))
        self.assertEqual(read_descriptor(port), (5, 1, 0x81))
        self.assertEqual(port.read(5), b'')
        port.write(request(0xF0, struct.pack('<H', 660)))
        self.assertEqual(len(read_exact(port, 50)), 50)
        port.write(request(0xF0, struct.pack('<H', 0)))
        time.sleep(0.1)
        port.reset_input_buffer()
        time.sleep(0.1)
        self.assertEqual(port.in_waiting, 0)


class TestScan(EmulatorTest):

    def read_revolutions(self, port, count=1):
        """Lists of nodes, each from one start bit to the next."""
        revolutions, current = [], None
        self.start_times = []
        for _ in range(20000):
            node = decode_node(read_exact(port, 5))
            self.assertIsNotNone(node)
            if node[0]:
                self.start_times.append(time.monotonic())
                if current is not None:
                    revolutions.append(current)
                    if len(revolutions) == count:
                        return revolutions
                current = []
            if current is not None:
                current.append(node)
        self.fail('no complete revolution')

    def read_revolution(self, port):
        return self.read_revolutions(port)[0]

    def test_scan_reproduces_the_file(self):
        path, points = self.write_scan_file()
        _, port = self.connect('--scan-file', path, '--fast')
        port.write(request(0x20))
        self.assertEqual(read_descriptor(port), (5, 1, 0x81))
        nodes = self.read_revolution(port)
        self.assertEqual(len(nodes), len(points))
        cw = [n[2] for n in nodes]
        self.assertEqual(cw, sorted(cw))  # the device turns clockwise
        decoded = sorted(((360.0 - n[2]) % 360.0, n[3], n[1]) for n in nodes)
        for (angle, rng), (d_angle, d_mm, quality) in zip(sorted(points), decoded):
            self.assertLessEqual(angle_diff(angle, d_angle), 1.0 / 64.0)
            self.assertLessEqual(abs(rng * 1000.0 - d_mm), 1.0)
            self.assertEqual(quality == 0, rng == 0.0)

    def test_json_scan_file(self):
        path = os.path.join(self.tmp, 'scan.json')
        with open(path, 'w') as f:
            f.write('[[0, 1.0], [90, 2.0], [180, 3.0], [270, 4.0]]')
        _, port = self.connect('--scan-file', path, '--fast')
        port.write(request(0x20))
        read_descriptor(port)
        nodes = self.read_revolution(port)
        got = sorted((round((360.0 - n[2]) % 360.0), n[3]) for n in nodes)
        self.assertEqual(got, [(0, 1000.0), (90, 2000.0), (180, 3000.0), (270, 4000.0)])

    def test_real_time_rate(self):
        _, port = self.connect('--model', 'A1', '--rate-hz', '10')
        port.write(request(0x20))
        read_descriptor(port)
        revolutions = self.read_revolutions(port, 3)
        self.assertEqual([len(r) for r in revolutions], [200] * 3)  # 2 kHz / 10 Hz
        elapsed = self.start_times[-1] - self.start_times[0]
        self.assertAlmostEqual(elapsed, 0.3, delta=0.05)

    def test_built_in_room(self):
        _, port = self.connect('--fast')
        port.write(request(0x20))
        read_descriptor(port)
        for _, _, cw, mm in self.read_revolution(port):
            self.assertTrue(on_room_walls((360.0 - cw) % 360.0, mm / 1000.0))

    def test_stop_ends_the_stream(self):
        _, port = self.connect()
        port.write(request(0x20))
        read_descriptor(port)
        port.write(request(0x25))
        time.sleep(0.1)
        port.reset_input_buffer()
        time.sleep(0.1)
        self.assertEqual(port.in_waiting, 0)


class TestExpressScan(EmulatorTest):

    def read_capsules(self, port, length, n):
        packets = [read_exact(port, length) for _ in range(n)]
        for p in packets:
            self.assertEqual(len(p), length)
            self.assertTrue(capsule_checksum_ok(p))
        starts = [capsule_start(p)[1] for p in packets]
        self.assertEqual(starts, [True] + [False] * (n - 1))
        return packets

    def test_legacy_capsules(self):
        _, port = self.connect('--model', 'A2M8', '--fast')
        port.write(request(0x82, bytes(5)))
        self.assertEqual(read_descriptor(port), (84, 1, 0x82))
        packets = self.read_capsules(port, 84, 30)
        points = capsule_points(packets, 32, lambda p, q: legacy_distances(p))
        self.assertEqual(len(points), 29 * 32)
        for angle, r in points:
            self.assertTrue(on_room_walls(angle, r), (angle, r))

    def test_dense_capsules(self):
        _, port = self.connect('--model', 'S1', '--fast')
        port.write(request(0x82, bytes([1, 0, 0, 0, 0])))
        self.assertEqual(read_descriptor(port), (84, 1, 0x85))
        packets = self.read_capsules(port, 84, 30)
        for angle, r in capsule_points(packets, 40, lambda p, q: dense_distances(p)):
            self.assertTrue(on_room_walls(angle, r), (angle, r))

    def test_ultra_capsules(self):
        _, port = self.connect('--model', 'A3', '--fast')
        port.write(request(0x82, bytes([3, 0, 0, 0, 0])))
        self.assertEqual(read_descriptor(port), (132, 1, 0x84))
        packets = self.read_capsules(port, 132, 40)
        points = capsule_points(packets, 96, ultra_distances, sdk_ultra_offset)
        valid = [p for p in points if p[1] > 0]
        self.assertGreater(len(valid), 0.99 * len(points))
        for angle, r in valid:
            self.assertTrue(on_room_walls(angle, r, tol=0.05), (angle, r))

    def test_ultra_without_offset(self):
        _, port = self.connect('--model', 'A3', '--fast', '--no-ultra-offset')
        port.write(request(0x82, bytes([2, 0, 0, 0, 0])))
        self.assertEqual(read_descriptor(port), (132, 1, 0x84))
        packets = self.read_capsules(port, 132, 20)
        for angle, r in capsule_points(packets, 96, ultra_distances):
            if r > 0:
                self.assertTrue(on_room_walls(angle, r, tol=0.05), (angle, r))

    def test_capsules_follow_the_file(self):
        path, points = self.write_scan_file()
        _, port = self.connect('--model', 'A2M8', '--fast', '--scan-file', path)
        port.write(request(0x82, bytes(5)))
        read_descriptor(port)
        packets = self.read_capsules(port, 84, 12)
        decoded = capsule_points(packets, 32, lambda p, q: legacy_distances(p))
        by_angle = dict((round(a * 10), r) for a, r in points)
        matched = [by_angle.get(round(a * 10)) for a, _ in decoded]
        self.assertGreater(sum(1 for m in matched if m is not None), 0.9 * len(decoded))
        for (a, r), want in zip(decoded, matched):
            if want is not None:
                self.assertAlmostEqual(r, want, delta=0.001)


class TestFaults(EmulatorTest):

    def stream_bytes(self, corrupt, n):
        path, _ = self.write_scan_file()
        _, port = self.connect('--scan-file', path, '--fast', '--corrupt', str(corrupt),
                               '--seed', '7')
        port.write(request(0x20))
        self.assertEqual(read_descriptor(port), (5, 1, 0x81))
        return read_exact(port, n, timeout=10.0)

    def test_one_percent_corruption(self):
        n = 50000
        clean = self.stream_bytes(0.0, n)
        dirty = self.stream_bytes(0.01, n)
        self.assertEqual((len(clean), len(dirty)), (n, n))
        flipped = sum(1 for a, b in zip(clean, dirty) if a != b)
        self.assertGreater(flipped, 0.007 * n)
        self.assertLess(flipped, 0.013 * n)

    def test_stall_after_revolutions(self):
        _, port = self.connect('--model', 'A1', '--rate-hz', '20', '--stall-after', '2',
                               '--stall-s', '0.6')
        port.write(request(0x20))
        read_descriptor(port)
        gaps, last = [], time.monotonic()
        deadline = last + 2.0
        while time.monotonic() < deadline:
            if port.read(5):
                now = time.monotonic()
                gaps.append(now - last)
                last = now
        self.assertGreater(max(gaps), 0.5)
        self.assertGreater(len(gaps), 200)  # streaming resumed after the stall

    def test_sigusr1_toggles_a_stall(self):
        emu, port = self.connect('--model', 'A1')
        port.write(request(0x20))
        read_descriptor(port)
        self.assertEqual(len(read_exact(port, 50)), 50)
        emu.signal(signal.SIGUSR1)
        time.sleep(0.1)
        port.reset_input_buffer()
        self.assertEqual(port.read(5), b'')
        emu.signal(signal.SIGUSR1)
        self.assertEqual(len(read_exact(port, 50)), 50)

    def wait_for_new_target(self, link, old, timeout=5.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if os.path.islink(link) and os.readlink(link) != old:
                return os.readlink(link)
            time.sleep(0.02)
        self.fail('the link was not recreated')

    def read_until_unplugged(self, port):
        try:
            for _ in range(10000):
                if not port.read(4096):
                    return
        except (serial.SerialException, OSError):
            return
        self.fail('still connected')

    def test_disconnect_and_reconnect_via_link(self):
        link = os.path.join(self.tmp, 'rplidar')
        emu = self.start('--link', link, '--model', 'A1', '--rate-hz', '20',
                         '--disconnect-after', '3', '--reconnect-s', '0.3')
        old = os.readlink(link)
        self.assertEqual(old, emu.path)
        port = serial.Serial(link, 115200, timeout=0.5)
        port.write(request(0x20))
        read_descriptor(port)
        self.read_until_unplugged(port)
        port.close()
        new = self.wait_for_new_target(link, old)
        port = serial.Serial(link, 115200, timeout=0.5)
        self.ports.append(port)
        self.assertEqual(ask(port, 0x52)[3], b'\x00\x00\x00')
        self.assertEqual(emu.read_line(), new)

    def test_sigusr2_forces_a_disconnect(self):
        link = os.path.join(self.tmp, 'rplidar')
        emu = self.start('--link', link, '--reconnect-s', '0.2')
        old = os.readlink(link)
        port = serial.Serial(link, 115200, timeout=0.5)
        self.assertEqual(ask(port, 0x52)[3], b'\x00\x00\x00')
        emu.signal(signal.SIGUSR2)
        self.read_until_unplugged(port)
        port.close()
        self.wait_for_new_target(link, old)
        port = serial.Serial(link, 115200, timeout=0.5)
        self.ports.append(port)
        self.assertEqual(ask(port, 0x50)[2], 0x04)

    def test_sigterm_removes_the_link(self):
        link = os.path.join(self.tmp, 'rplidar')
        emu = Emulator('--link', link)
        self.assertTrue(os.path.islink(link))
        self.assertEqual(emu.stop(), 0)
        self.assertFalse(os.path.lexists(link))

    def test_sigint_exits_cleanly(self):
        emu = Emulator('--fast')
        port = emu.open()
        port.write(request(0x20))
        read_descriptor(port)
        emu.signal(signal.SIGINT)
        self.assertEqual(emu.proc.wait(timeout=5), 0)
        port.close()
        emu.stop()


if __name__ == '__main__':
    unittest.main()
