#!/usr/bin/env python3
"""Writes the small importer fixtures of tests/data (bytes exact). Re-run to regenerate.
Bigger cases (10 MB line, huge files, paths with spaces) are made by the tests at run time."""
import gzip
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def w(name, data):
    if isinstance(data, str):
        data = data.encode("utf-8")
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


def rows(n, t0=0.0, dt=0.01, fmt="{t:.2f},{a},{b}\n", start=0):
    return "".join(fmt.format(t=t0 + i * dt, a=(i * 7) % 5 - 2, b=(i * 3) % 4, i=i) for i in range(start, start + n))


HDR = "time,ax,ay\n"
BASE = HDR + rows(10)

# 1 files
w("empty.csv", b"")
w("blank_only.csv", "\n  \n\t\n\n")
w("comments_only.csv", "# logger\n// more\n% and more\n")
# 2
w("header_only.csv", "time,ax,ay\n")
w("single_row.csv", "time,ax,ay\n0.00,1.5,2.5\n")
w("few_rows.csv", HDR + rows(3))
# 3 encodings
w("bom_utf8.csv", b"\xef\xbb\xbf" + BASE.encode())
w("utf16le.csv", b"\xff\xfe" + BASE.encode("utf-16-le"))
w("utf16be.csv", b"\xfe\xff" + BASE.encode("utf-16-be"))
w("latin1_header.csv", b"time,temp \xb0C,rate \xb5g\n" + rows(10).encode())
# 4 line endings
w("crlf.csv", BASE.replace("\n", "\r\n"))
w("cr_only.csv", BASE.replace("\n", "\r"))
lines = BASE.split("\n")
mixed = ""
for i, ln in enumerate(lines[:-1]):
    mixed += ln + ["\n", "\r\n", "\r"][i % 3]
w("mixed_endings.csv", mixed)
w("no_final_newline.csv", BASE.rstrip("\n"))
w("truncated_last_line.csv", BASE + "0.10,1")
# 5 binary
w("binary_nul.csv", HDR.encode() + b"0.00,1,2\n0.01,1\x00\x00,2\n0.02,1,2\n")
w("binary_junk.csv", bytes(range(256)) * 4)
# 7 delimiters
w("semicolon.csv", BASE.replace(",", ";"))
w("tab.tsv", BASE.replace(",", "\t"))
w("spaces.txt", "time   ax    ay\n" + "".join("  {:.2f}   {}    {}\n".format(i * 0.01, (i * 7) % 5 - 2, (i * 3) % 4) for i in range(10)))
w("tab_space_mixed.txt", "time\t ax  ay\n" + "".join("{:.2f} \t{}\t  {}\n".format(i * 0.01, (i * 7) % 5 - 2, (i * 3) % 4) for i in range(10)))
w("trailing_delimiter.csv", "time,ax,ay,\n" + "".join("{:.2f},{},{},\n".format(i * 0.01, (i * 7) % 5 - 2, (i * 3) % 4) for i in range(10)))
# 8 quoting and names
w("quoted.csv", '"time, s","acc ""x""",note\n' + "".join('"{:.2f}","{}","a, b"\n'.format(i * 0.01, (i * 7) % 5 - 2) for i in range(10)))
w("duplicate_names.csv", "time,ax,ax,\n".rstrip(",\n") + ",\n" + "".join("{:.2f},{},{},{}\n".format(i * 0.01, i, 2 * i, 3 * i) for i in range(10)))
w("no_header.csv", "".join("{},{}\n".format((i * 7) % 5 - 2, (i * 3) % 4) for i in range(10)))
# 9 preamble
w("preamble.csv", "Logger XYZ v2.1 started 2024-05-01 12:00\n# sensor: IMU-42\n// rate 100 Hz\n% matlab style\nSerial no: 1234\n\n" + BASE)
w("hash_timestamp.csv", "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1]\n" +
  "".join("{},{},{}\n".format(1403636579758555392 + i * 5000000, 0.001 * i, -0.002 * i) for i in range(10)))
# 10 field counts
w("too_few_fields.csv", HDR + rows(4) + "0.04,1\n" + rows(3, start=5))
w("too_many_fields.csv", HDR + rows(4) + "0.04,1,2,3\n" + rows(3, start=5))
# 11 numbers
w("numbers_valid.csv", "time,v\n0,+1\n0.01, 1 \n0.02,1.\n0.03,.5\n0.04,1E-3\n0.05,-0\n")
for name, bad in [("hex", "0x1A"), ("underscore", "1_000"), ("exp", "1e"), ("double_sign", "--1"),
                  ("double_dot", "1..2")]:
    w("bad_number_%s.csv" % name, "time,v\n0,1\n0.01,2\n0.02,%s\n0.03,4\n" % bad)
w("bad_number_thousands.csv", "time;v\n0;1\n0,01;2\n".replace("0,01", "0.01") + "0.02;1,234.5\n0.03;4\n")
w("thousands_comma.csv", "time,v\n0,1\n0.01,2\n0.02,1,234.5\n0.03,4\n")
# 12 decimal comma
w("decimal_comma.csv", "zeit;ax;ay\n" + "".join("{};{};{}\n".format(("%.2f" % (i * 0.01)).replace(".", ","), ("%.1f" % (1.5 + i)).replace(".", ","), ("%.1f" % (2.3 - i)).replace(".", ",")) for i in range(10)))
w("decimal_comma_no_time.csv", "1,5;2,3\n1,6;2,4\n1,7;2,5\n1,8;2,6\n")
# 13 non-finite, empty, text
for name, bad in [("nan", "nan"), ("NaN", "NaN"), ("inf", "inf"), ("minus_infinity", "-Infinity"), ("1e999", "1e999")]:
    w("nonfinite_%s.csv" % name, "time,v\n0,1\n0.01,2\n0.02,%s\n0.03,4\n" % bad)
w("empty_cell.csv", "time,ax,ay\n0,1,2\n0.01,,2\n0.02,1,2\n0.03,1,2\n")
w("text_cell.csv", "time,ax,ay\n0,1,2\n0.01,1,2\n0.02,1,oops\n0.03,1,2\n")
# 15 time problems
w("non_monotonic.csv", HDR + rows(5) + "0.035,1,1\n" + rows(4, t0=0.045, fmt="{t:.3f},{a},{b}\n"))
w("duplicate_time.csv", HDR + rows(5) + "0.04,1,1\n" + rows(4, start=5))
w("constant_time.csv", HDR + "".join("5.00,{},{}\n".format(i, i) for i in range(10)))
# 16 gaps and jitter
w("gap.csv", HDR + rows(5) + rows(5, start=8))
gaps = HDR
i = 0
for seg in range(5):
    gaps += rows(4, start=i)
    i += 4 + 3
w("many_gaps.csv", gaps)
jit = HDR
for k in range(50):
    j = ((k * 37) % 11 - 5) * 0.0002  # deterministic jitter of up to +-1 ms
    jit += "{:.4f},{},{}\n".format(k * 0.01 + j, (k * 7) % 5 - 2, (k * 3) % 4)
w("jitter.csv", jit)
# 17 time formats
w("epoch_9_decimals.csv", "time,ax\n" + "".join("{}.{:09d},{}\n".format(1700000000 + (123456789 + k * 2500000) // 1000000000, (123456789 + k * 2500000) % 1000000000, k % 3) for k in range(400)))
w("ns_near_2p63.csv", "time_ns,ax\n" + "".join("{},{}\n".format(9223372036800000000 + k * 10000000, k % 3) for k in range(10)))
w("negative_times.csv", "time,ax\n" + "".join("{:.3f},{}\n".format(-0.05 + k * 0.01, k % 3) for k in range(10)))
w("tick_wrap_u32.csv", "ticks_us,ax\n" + "".join("{},{}\n".format((4294927296 + k * 10000) % 4294967296, k % 3) for k in range(10)))
# 19 signals
w("constant_signal.csv", HDR + "".join("{:.2f},1.25,{}\n".format(k * 0.01, (k * 7) % 5) for k in range(100)))
clip = HDR
for k in range(200):
    v = ((k * 37) % 19 - 9) * 0.1
    if 50 <= k < 80:
        v = 2.5
    clip += "{:.2f},{:.1f},{}\n".format(k * 0.01, v if not (50 <= k < 80) else 2.5, (k * 3) % 7)
w("clipped.csv", clip.replace(",2.5,", ",2.5,"))
# 21 quantization: noise SD ~1e-7 printed with 6 decimals
import random
rnd = random.Random(7)
q = "time,ax\n"
for k in range(500):
    q += "{:.2f},{:.6f}\n".format(k * 0.01, 9.80665 + rnd.gauss(0, 4e-7))
w("quantized_6dp.csv", q)
w("integer_counts.csv", "time,counts\n" + "".join("{:.2f},{}\n".format(k * 0.01, 16384 + ((k * 7) % 3 - 1)) for k in range(200)))
# .gz and several files
w("data.csv.gz", gzip.compress(BASE.encode(), mtime=0))
w("run_a.csv", HDR + rows(20))
w("run_b.csv", HDR + rows(30, t0=100.0))
w("run_mismatch.csv", "time,gx,gy\n" + rows(10))
w("units_g.csv", "time,ax_counts,gz_dps\n" + "".join("{:.2f},{},{}\n".format(k * 0.01, 16384 + k % 3, 0.5 * (k % 4)) for k in range(10)))
w("rate_only.csv", "ax,ay\n" + "".join("{},{}\n".format(k, 2 * k) for k in range(10)))
