#!/usr/bin/python3
# Writes the same IMU samples as a CSV into the formats' own tools: a ROS 1 bag (python3-rosbag with
# sensor_msgs/Imu, plain, bz2 and lz4 chunks, plus a Vector3Stamped topic), HDF5 (h5py), MATLAB v5
# (scipy.io.savemat); MAT v7.3 is written through matio's own API by tests/log_writers.hpp.
# usage: make_log_fixtures.py SAMPLES.csv OUTDIR
#   SAMPLES.csv: header "time,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z", time as SEC.NNNNNNNNN
# SPDX-License-Identifier: GPL-3.0-or-later
import sys
import os

import numpy as np


def read_csv(path):
    secs, nsecs, rows = [], [], []
    with open(path) as f:
        next(f)
        for line in f:
            fields = line.strip().split(',')
            s, n = fields[0].split('.')
            secs.append(int(s))
            nsecs.append(int(n))
            rows.append([float(x) for x in fields[1:]])
    return np.array(secs, dtype=np.int64), np.array(nsecs, dtype=np.int64), np.array(rows, dtype=np.float64)


def write_bags(secs, nsecs, v, out):
    import rosbag
    import genpy
    from sensor_msgs.msg import Imu
    from geometry_msgs.msg import Vector3Stamped
    for comp in ('none', 'bz2', 'lz4'):
        # a small chunk threshold so that the file has many chunks
        with rosbag.Bag(os.path.join(out, 'imu_%s.bag' % comp), 'w', compression=comp, chunk_threshold=4096) as bag:
            for i in range(len(secs)):
                stamp = genpy.Time(int(secs[i]), int(nsecs[i]))
                m = Imu()
                m.header.seq = i
                m.header.stamp = stamp
                m.header.frame_id = 'imu_link'
                m.orientation_covariance[0] = -1.0
                m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = v[i, 0:3]
                m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z = v[i, 3:6]
                # record time 1 ms after the stamp, as a driver would
                bag.write('/imu/data', m, stamp + genpy.Duration(0, 1000000))
                if comp == 'none':
                    w = Vector3Stamped()
                    w.header.stamp = stamp
                    w.vector.x, w.vector.y, w.vector.z = v[i, 0:3]
                    bag.write('/gyro', w, stamp)
    # two IMU topics: an import must ask for --topic
    with rosbag.Bag(os.path.join(out, 'two_imus.bag'), 'w') as bag:
        for i in range(min(50, len(secs))):
            m = Imu()
            m.header.stamp = genpy.Time(int(secs[i]), int(nsecs[i]))
            bag.write('/imu_a', m, m.header.stamp)
            bag.write('/imu_b', m, m.header.stamp)


def write_hdf5(t, v, out):
    import h5py
    with h5py.File(os.path.join(out, 'imu.h5'), 'w') as f:
        g = f.create_group('imu')
        g.create_dataset('time', data=t)
        g.create_dataset('gyro', data=v[:, 0:3])
        g.create_dataset('accel', data=v[:, 3:6])
        f.create_dataset('notes_len', data=np.arange(5.0))  # a dataset of another length: not taken
    with h5py.File(os.path.join(out, 'imu_ns.h5'), 'w') as f:
        f.create_dataset('time_ns', data=T_NS)
        for k, name in enumerate(('gyro_x', 'gyro_y', 'gyro_z', 'accel_x', 'accel_y', 'accel_z')):
            f.create_dataset(name, data=v[:, k])
    nan = v.copy()
    nan[41, 2] = np.nan
    with h5py.File(os.path.join(out, 'imu_nan.h5'), 'w') as f:
        f.create_dataset('time_ns', data=T_NS)
        f.create_dataset('gyro', data=nan[:, 0:3])


def write_mat(t, v, out):
    import scipy.io
    scipy.io.savemat(os.path.join(out, 'imu_v5.mat'), {'time': t.reshape(-1, 1), 'gyro': v[:, 0:3],
                                                        'accel': v[:, 3:6]})
    scipy.io.savemat(os.path.join(out, 'imu_v7.mat'), {'time': t.reshape(-1, 1), 'gyro': v[:, 0:3],
                                                        'accel': v[:, 3:6]}, do_compression=True)


if __name__ == '__main__':
    csv, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    secs, nsecs, v = read_csv(csv)
    T_NS = secs * 1000000000 + nsecs
    t = secs.astype(np.float64) + nsecs.astype(np.float64) * 1e-9
    write_bags(secs, nsecs, v, out)
    write_hdf5(t, v, out)
    write_mat(t, v, out)
