#!/usr/bin/python3
"""Writes samples/runup.wav: a synthetic engine run-up as an accelerometer would see it.

An inline-4 engine accelerates linearly from 1500 to 3000 rpm in 4 s. Its 2nd and 4th orders
(the firing order and its harmonic) drive the signal with amplitudes 0.5 and 0.2, each phase
being the order times the integrated crank angle; a fixed 84.2 Hz structural resonance (the
4th natural frequency of the paper's driveline) rings faintly; seeded white noise sits beneath.
Mono, 8 kHz, 16-bit PCM: 64 kB. Standard library only, so it runs on any python3.
"""
import math
import random
import struct
import wave

FS = 8000
DURATION = 4.0
RPM0, RPM1 = 1500.0, 3000.0

rng = random.Random(20261212)
n = int(FS * DURATION)
frames = bytearray()
for i in range(n):
    t = i / FS
    # crank angle = integral of the engine speed (rad)
    w0 = RPM0 * 2 * math.pi / 60
    w1 = RPM1 * 2 * math.pi / 60
    angle = w0 * t + 0.5 * (w1 - w0) / DURATION * t * t
    x = 0.5 * math.sin(2 * angle) + 0.2 * math.sin(4 * angle)
    x += 0.05 * math.sin(2 * math.pi * 84.2 * t)
    x += 0.02 * rng.gauss(0.0, 1.0)
    frames += struct.pack('<h', max(-32768, min(32767, round(x * 32767 * 0.9))))

with wave.open('runup.wav', 'wb') as w:
    w.setnchannels(1)
    w.setsampwidth(2)
    w.setframerate(FS)
    w.writeframes(bytes(frames))
