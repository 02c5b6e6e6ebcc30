#!/usr/bin/env python3
"""Tests of the plant FMU (label fmu, docs/fmu.md), run with the venv's python.

  fmu_tests.py CASE --fmu abs_plant.fmu --ref abs-plant-fmu-ref --src REPO [--sim abs-sim]

Cases:
  model_description  fmpy validates the FMU (schema and model structure), fmpy.dump
                     reads it; variables, units and start values are the project's
                     (reference_aircraft.toml); the binary needs only libc and libm
  simulate           fmpy.simulate_fmu: brakes full on at 80 m/s on the dry runway (locked
                     wheels, eq. (1) from the outputs), and a stop from 5 m/s to standstill
  matches_plant      a command sequence recorded from an abs-sim closed-loop run, replayed
                     into the FMU and into abs_plant::Plant directly: every output, every
                     step, bit for bit
  table1_runways     the runway parameter (dry, wet, icy) and custom Burckhardt, Pacejka
                     and paper_literal coefficients equal the scenario files' runways, bit for bit
  bad_parameters     negative mass, NaN, an unknown runway index and more give fmi2Error
                     with a logged message naming the variable; nothing crashes
"""
import argparse
import ctypes
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import tomllib

import fmpy
import fmpy.validation
from fmpy import read_model_description, extract
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE,
                       fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE)

N_WHEELS_MAX = 4
H = 1e-3


class Failure(Exception):
    pass


def check(cond, msg):
    if not cond:
        raise Failure(msg)


def bits(x):
    return struct.unpack('<Q', struct.pack('<d', float(x)))[0]


# ---- running the FMU through fmpy's low-level API ------------------------------

class Slave:
    """One FMU instance with a logger that keeps every message."""

    def __init__(self, unzipdir, md, guid=None):
        self.md = md
        self.messages = []
        self.vr = {v.name: v for v in md.modelVariables}
        libc = ctypes.CDLL(None)
        libc.calloc.restype = ctypes.c_void_p
        libc.calloc.argtypes = [ctypes.c_size_t, ctypes.c_size_t]
        libc.free.argtypes = [ctypes.c_void_p]

        def logger(env, instance, status, category, message):
            self.messages.append((status, (category or b'').decode(), (message or b'').decode()))

        self._keep = [fmi2CallbackLoggerTYPE(logger), fmi2CallbackAllocateMemoryTYPE(libc.calloc),
                      fmi2CallbackFreeMemoryTYPE(libc.free)]
        cb = fmi2CallbackFunctions()
        cb.logger, cb.allocateMemory, cb.freeMemory = self._keep
        self.cb = cb
        self.fmu = FMU2Slave(guid=guid or md.guid, unzipDirectory=unzipdir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName='test')
        self.fmu.instantiate(callbacks=self.cb)
        self.t = 0.0

    def set(self, name, value):
        v = self.vr[name]
        if v.type == 'Real':
            self.fmu.setReal([v.valueReference], [float(value)])
        elif v.type == 'Integer':
            self.fmu.setInteger([v.valueReference], [int(value)])
        else:
            self.fmu.setBoolean([v.valueReference], [bool(value)])

    def get_all(self, names):
        out = {}
        by_type = {}
        for n in names:
            by_type.setdefault(self.vr[n].type, []).append(n)
        for typ, ns in by_type.items():
            vrs = [self.vr[n].valueReference for n in ns]
            vals = {'Real': self.fmu.getReal, 'Integer': self.fmu.getInteger, 'Boolean': self.fmu.getBoolean}[typ](vrs)
            for n, x in zip(ns, vals):
                out[n] = float(x)
        return out

    def init(self, params):
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        for k, v in params.items():
            self.set(k, v)
        self.fmu.exitInitializationMode()

    def step(self, h):
        self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t += h

    def close(self):
        try:
            self.fmu.terminate()
        except FMICallException:
            pass
        self.fmu.freeInstance()


def outputs(md):
    return [v.name for v in md.modelVariables if v.causality == 'output']


def run_fmu(unzipdir, md, params, commands):
    """Rows of outputs (+ time): at t = 0, then after each step; commands: (h, cmd0..3, demand)."""
    s = Slave(unzipdir, md)
    names = outputs(md)
    s.init(params)
    rows = []
    row = s.get_all(names)
    row['time'] = s.t
    rows.append(row)
    for c in commands:
        for w in range(N_WHEELS_MAX):
            s.set(f'motor_cmd_{w}', c[1 + w])
        s.set('pedal_demand', c[5])
        s.step(c[0])
        row = s.get_all(names)
        row['time'] = s.t
        rows.append(row)
    s.close()
    return rows


def run_reference(ref, scenario_path, commands, tmp):
    cmd_path = os.path.join(tmp, 'commands.csv')
    out_path = os.path.join(tmp, 'reference.csv')
    with open(cmd_path, 'w') as f:
        f.write('h,' + ','.join(f'motor_cmd_{w}' for w in range(N_WHEELS_MAX)) + ',pedal_demand\n')
        for c in commands:
            f.write(','.join(float(x).hex() for x in c) + '\n')
    p = subprocess.run([ref, scenario_path, cmd_path, out_path], capture_output=True, text=True)
    check(p.returncode == 0, f'abs-plant-fmu-ref failed ({p.returncode}): {p.stderr.strip()}')
    with open(out_path) as f:
        header = f.readline().strip().split(',')
        rows = [dict(zip(header, (float.fromhex(x) for x in line.strip().split(',')))) for line in f if line.strip()]
    return rows


def compare_exact(fmu_rows, ref_rows, what):
    check(len(fmu_rows) == len(ref_rows), f'{what}: {len(fmu_rows)} FMU rows, {len(ref_rows)} reference rows')
    ref_cols = set(ref_rows[0])
    fmu_cols = set(fmu_rows[0])
    check(fmu_cols == ref_cols,
          f'{what}: outputs not covered by the reference: {sorted(fmu_cols - ref_cols)}; '
          f'reference columns not in the FMU: {sorted(ref_cols - fmu_cols)}')
    # time: the FMU master's sum of h; the plant's own sum is in the same order, so equal too
    for k, (a, b) in enumerate(zip(fmu_rows, ref_rows)):
        for col in sorted(ref_cols):
            if bits(a[col]) != bits(b[col]):
                raise Failure(f'{what}: step {k} (t = {b["time"]:.4f} s), {col}: FMU {a[col]!r} '
                              f'({float(a[col]).hex()}) != Plant {b[col]!r} ({float(b[col]).hex()})')
    return len(fmu_rows) * len(ref_cols)


def scenario_toml(runway_block, extra=''):
    return f'[scenario]\nname = "fmu-test"\nv0 = 80.0\nt_max = 300.0\n\n{runway_block}\n{extra}'


def runway_block_from(path):
    with open(path, 'rb') as f:
        doc = tomllib.load(f)
    seg = doc['runway'][0]
    lines = ['[[runway]]']
    for k, v in seg.items():
        lines.append(f'{k} = {v!r}' if not isinstance(v, str) else f'{k} = "{v}"')
    return '\n'.join(lines) + '\n', seg


def ramp_commands(n, n_wheels=2):
    """An open-loop sequence that brakes, releases and reapplies: every regime of the EMA."""
    cmds = []
    for k in range(n):
        t = k * H
        u = 400.0 if t < 0.05 else (-300.0 if t < 0.08 else 150.0 * math.sin(40.0 * t))
        row = [H] + [u * (1.0 - 0.1 * w) if w < n_wheels else 0.0 for w in range(N_WHEELS_MAX)] + [8.0e6]
        cmds.append(row)
    return cmds


# ---- cases -------------------------------------------------------------------

def case_model_description(a, unzipdir, md, tmp):
    problems = fmpy.validation.validate_fmu(a.fmu)
    check(not problems, 'fmpy.validation.validate_fmu: ' + '; '.join(map(str, problems)))
    import contextlib
    import io
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        fmpy.dump(a.fmu)
    text = buf.getvalue()
    check('Co-Simulation' in text and 'motor_cmd_0' in text, 'fmpy.dump does not show the co-simulation interface')

    check(md.fmiVersion == '2.0' and md.coSimulation is not None and md.modelExchange is None,
          'not an FMI 2.0 co-simulation-only FMU')
    mi = md.coSimulation.modelIdentifier
    check(os.path.isfile(os.path.join(unzipdir, 'binaries', 'linux64', mi + '.so')),
          f'binaries/linux64/{mi}.so missing')
    by = {v.name: v for v in md.modelVariables}
    inputs = sorted(v.name for v in md.modelVariables if v.causality == 'input')
    check(inputs == sorted([f'motor_cmd_{w}' for w in range(N_WHEELS_MAX)] + ['pedal_demand']), f'inputs {inputs}')
    want_out = ['V', 'distance', 'sensor_ground_speed', 'sensor_accel', 'sensor_brake_demand']
    for w in range(N_WHEELS_MAX):
        want_out += [f'{s}_{w}' for s in ('wheel_speed', 'slip', 'mu', 'friction_force', 'pressure',
                                           'sensor_wheel_speed', 'sensor_pressure')]
    for n in want_out:
        check(n in by and by[n].causality == 'output', f'output {n} missing')
    # every Real has a unit defined in UnitDefinitions; inputs and parameters have start values
    units = {u.name for u in md.unitDefinitions}
    for v in md.modelVariables:
        if v.type == 'Real':
            check(v.unit in units, f'{v.name}: unit {v.unit!r} not defined')
        if v.causality in ('input', 'parameter'):
            check(v.start is not None, f'{v.name}: no start value')
    check(by['V'].unit == 'm/s' and by['pressure_0'].unit == 'Pa' and by['wheel_speed_0'].unit == 'rad/s'
          and by['motor_cmd_0'].unit == 'rad/s' and by['mass'].unit == 'kg', 'units of V, P, w, cmd, mass')
    # the start values are the reference aircraft of plant_host/params/reference_aircraft.toml
    with open(os.path.join(a.src, 'plant_host', 'params', 'reference_aircraft.toml'), 'rb') as f:
        ref = tomllib.load(f)['aircraft']
    for k, v in ref.items():
        check(k in by and by[k].causality == 'parameter', f'aircraft key {k} is not an FMU parameter')
        check(float(by[k].start) == float(v), f'parameter {k}: start {by[k].start} != reference aircraft {v}')
    # outputs list in ModelStructure, and only sensor_brake_demand feeds through from an input
    outs = {u.variable.name: u for u in md.outputs}
    check(set(outs) == {v.name for v in md.modelVariables if v.causality == 'output'}, 'ModelStructure/Outputs')
    through = sorted(n for n, u in outs.items() if u.dependencies)
    check(through == ['sensor_brake_demand'], f'direct feedthrough outputs {through}')
    # the binary is self-contained: no libstdc++, no libtomlplusplus
    if shutil.which('readelf'):
        p = subprocess.run(['readelf', '-d', os.path.join(unzipdir, 'binaries', 'linux64', mi + '.so')],
                           capture_output=True, text=True, check=True)
        needed = sorted(l.split('[')[1].rstrip(']') for l in p.stdout.splitlines() if '(NEEDED)' in l)
        allowed = {'libc.so.6', 'libm.so.6', 'ld-linux-x86-64.so.2'}
        if a.sanitized:  # a sanitizer build: the runtimes and the shared libstdc++ too, still no toml++
            allowed |= {'libasan.so.8', 'libubsan.so.1', 'libstdc++.so.6', 'libgcc_s.so.1'}
        check(set(needed) <= allowed, f'the FMU binary needs {needed}')
        print(f'binary needs {needed}')
    print(f'{len(md.modelVariables)} variables valid; start values = reference_aircraft.toml ({len(ref)} keys)')


def case_simulate(a, unzipdir, md, tmp):
    import numpy as np
    inp = np.array([(0.0, 400.0, 400.0, 0.0, 0.0, 10.0e6)],
                   dtype=[('time', float)] + [(f'motor_cmd_{w}', float) for w in range(4)] + [('pedal_demand', float)])
    names = ['V', 'distance', 'ax', 'slip_0', 'slip_1', 'pressure_0', 'mu_0', 'stopped', 'sensor_brake_demand',
             'wheel_speed_0', 'wheel_speed_2', 'pressure_3', 'friction_force_0', 'friction_force_1', 'nose_load',
             'drag', 'thrust']
    # 1. Brakes full on at 80 m/s on the dry runway, 4 s: the wheels lock.
    r = fmpy.simulate_fmu(a.fmu, validate=True, stop_time=4.0, step_size=H, output_interval=H, input=inp,
                          start_values={'runway': 1}, output=names, terminate=True)
    V, t = r['V'], r['time']
    check(len(V) == 4001 and V[0] == 80.0, f'{len(V)} samples, V(0) = {V[0]}')
    check(all(V[i + 1] < V[i] for i in range(len(V) - 1)), 'V did not fall at every step of a braked run')
    p_max = 10.0e6
    check(max(r['pressure_0']) <= p_max and max(r['pressure_0']) >= 0.999 * p_max,
          f'pressure peak {max(r["pressure_0"])} (the screw end stop is at p_max = 10 MPa)')
    # locked wheels on dry asphalt: slip 1 and mu at Burckhardt's locked-wheel value 0.760
    i = len(V) // 2
    mu_locked = 1.2801 * (1 - math.exp(-23.99)) - 0.52
    check(r['slip_0'][i] == 1.0 and abs(r['mu_0'][i] - mu_locked) < 1e-12,
          f'mid-run slip {r["slip_0"][i]}, mu {r["mu_0"][i]} (locked: 1, {mu_locked})')
    # eq. (1) from the outputs: m dV/dt = -(drag + sum F_f + mu_r N_n - thrust)
    m, mu_r = 12000.0, 0.02
    for k in range(0, len(V), 250):
        rhs = -(r['drag'][k] + r['friction_force_0'][k] + r['friction_force_1'][k] + mu_r * r['nose_load'][k]
                - r['thrust'][k]) / m
        check(abs(r['ax'][k] - rhs) <= 1e-12 * max(1.0, abs(rhs)), f't = {t[k]}: ax {r["ax"][k]} != forces/m {rhs}')
    # the distance integrates V (trapezoids over 1 ms against the plant's RK4)
    trap = float(np.sum(0.5 * (V[1:] + V[:-1]) * np.diff(t)))
    check(abs(trap - r['distance'][-1]) < 1e-4 * r['distance'][-1], f'distance {r["distance"][-1]} vs integral {trap}')
    check(all(x == 10.0e6 for x in r['sensor_brake_demand']), 'sensor_brake_demand is not the pedal_demand input')
    check(max(abs(x) for x in r['wheel_speed_2']) == 0 and max(abs(x) for x in r['pressure_3']) == 0,
          'wheels beyond n_wheels = 2 do not read 0')
    check(not any(r['stopped']), 'stopped at speed')
    print(f'80 m/s, 4 s: V {V[-1]:.2f} m/s, {r["distance"][-1]:.1f} m, wheels locked, eq. (1) holds')
    # 2. From 5 m/s to standstill: stopped, nothing rolls backwards.
    r = fmpy.simulate_fmu(a.fmu, validate=True, stop_time=2.0, step_size=H, output_interval=H, input=inp,
                          start_values={'runway': 1, 'v0': 5.0}, output=names, terminate=True)
    check(bool(r['stopped'][-1]), f'not stopped after 2 s from 5 m/s (V = {r["V"][-1]})')
    check(min(r['V']) >= 0.0 and min(r['wheel_speed_0']) >= 0.0, 'negative speed')
    k = int(np.argmax(r['stopped']))
    check(r['V'][k] < 0.5 <= r['V'][k - 1], 'stopped does not switch at stop_speed = 0.5 m/s')
    print(f'5 m/s: stopped at t = {r["time"][k]:.3f} s after {r["distance"][k]:.2f} m')


def case_matches_plant(a, unzipdir, md, tmp):
    check(a.sim and os.access(a.sim, os.X_OK), '--sim abs-sim is needed for the recorded command sequence')
    block, seg = runway_block_from(os.path.join(a.src, 'hil', 'scenarios', 'wet.toml'))
    # Sensor noise, quantisation, delay and dropout on, and an aircraft override, so that
    # the random stream, the delay lines and the parameter mapping are all compared.
    extra = ('[aircraft]\nmass = 11500.0\n\n[sensors]\nseed = 7\n'
             '[sensors.wheel_speed]\nnoise_std = 0.2\nquant_step = 0.01\ndelay_periods = 2\ndropout = 0.02\n'
             '[sensors.ground_speed]\nnoise_std = 0.05\ndelay_periods = 1\n'
             '[sensors.pressure]\nnoise_std = 2000.0\ndropout = 0.01\n'
             '[sensors.accel]\nnoise_std = 0.1\nquant_step = 0.001\n\n'
             '[simulation]\nsubsteps = 6\n\n[controller]\nalgorithm = "nsmcr"\nlambda_d = 0.10\nlambda_p = 0.13\n')
    sc_path = os.path.join(tmp, 'wet-short.toml')
    with open(sc_path, 'w') as f:
        f.write(scenario_toml(block, extra).replace('t_max = 300.0', 't_max = 2.5'))
    trace = os.path.join(tmp, 'trace.csv')
    p = subprocess.run([a.sim, sc_path, '--trace', trace, '--quiet'], capture_output=True, text=True)
    # exit 1: not stopped by t_max = 2.5 s, as intended (the first seconds of the stop)
    check(p.returncode in (0, 1) and os.path.isfile(trace), f'abs-sim failed ({p.returncode}): {p.stderr.strip()}')
    with open(trace) as f:
        header = f.readline().strip().split(',')
        rec = [dict(zip(header, line.strip().split(','))) for line in f if line.strip()]
    check(len(rec) >= 2000, f'abs-sim trace has {len(rec)} rows')
    # trace row k: the commands the EMACs held over period k, and the demand the BCU read
    commands = [[H, float(r['cmd0']), float(r['cmd1']), 0.0, 0.0, float(r['demand'])] for r in rec]
    params = {'runway': 2, 'mass': 11500.0, 'sensor_seed': 7, 'substeps': 6,
              'wheel_speed_noise_std': 0.2, 'wheel_speed_quant_step': 0.01, 'wheel_speed_delay_periods': 2,
              'wheel_speed_dropout': 0.02, 'ground_speed_noise_std': 0.05, 'ground_speed_delay_periods': 1,
              'pressure_noise_std': 2000.0, 'pressure_dropout': 0.01, 'accel_noise_std': 0.1,
              'accel_quant_step': 0.001}
    ref_rows = run_reference(a.ref, sc_path, commands, tmp)
    fmu_rows = run_fmu(unzipdir, md, params, commands)
    n = compare_exact(fmu_rows, ref_rows, 'recorded wet-runway commands')
    # the trajectory is not trivial: the ABS regime, the sensor models at work
    check(max(r['slip_0'] for r in ref_rows) > 0.05, 'no braking slip in the recorded run')
    check(max(r['pressure_1'] for r in ref_rows) > 1.0e6, 'no brake pressure in the recorded run')
    check(any(r['sensor_wheel_speed_valid_0'] == 0.0 for r in ref_rows[1:]), 'no wheel-speed dropout seen')
    check(any(r['sensor_wheel_speed_0'] != r['wheel_speed_0'] for r in ref_rows[1:]), 'no sensor noise seen')
    # and the replay is the recorded run (the trace prints V with 5 decimals, commands with 3)
    dv = max(abs(float(rec[k]['V']) - fmu_rows[k]['V']) for k in range(len(rec)))
    check(dv < 1e-3, f'the replay departs from the recorded abs-sim run by {dv} m/s')
    print(f'{len(commands)} steps, {n} values equal bit for bit; replay within {dv:.1e} m/s of the abs-sim trace')


def case_table1_runways(a, unzipdir, md, tmp):
    total = 0
    for idx, name in ((1, 'dry'), (2, 'wet'), (3, 'icy')):
        path = os.path.join(a.src, 'hil', 'scenarios', f'{name}.toml')
        cmds = ramp_commands(300)
        total += compare_exact(run_fmu(unzipdir, md, {'runway': idx}, cmds), run_reference(a.ref, path, cmds, tmp),
                               f'runway = {idx} vs {name}.toml')
    customs = [
        ({'tyre_model': 0, 'tyre_c1': 1.1, 'tyre_c2': 20.0, 'tyre_c3': 0.4},
         '[[runway]]\nmodel = "burckhardt"\nc1 = 1.1\nc2 = 20.0\nc3 = 0.4\n'),
        ({'tyre_model': 1, 'tyre_B': 12.0, 'tyre_C': 1.65, 'tyre_D': 0.9, 'tyre_E': 0.5},
         '[[runway]]\nmodel = "pacejka"\nB = 12.0\nC = 1.65\nD = 0.9\nE = 0.5\n'),
        ({'tyre_model': 2, 'tyre_B': 23.99, 'tyre_C': 0.52, 'tyre_D': 1.2801},
         '[[runway]]\nmodel = "paper_literal"\nD = 1.2801\nB = 23.99\nC = 0.52\n'),
    ]
    for params, block in customs:
        path = os.path.join(tmp, 'custom.toml')
        with open(path, 'w') as f:
            f.write(scenario_toml(block, '[aircraft]\nn_wheels = 3\n'))
        cmds = ramp_commands(300, n_wheels=3)
        total += compare_exact(run_fmu(unzipdir, md, dict(params, runway=0, n_wheels=3), cmds),
                               run_reference(a.ref, path, cmds, tmp), f'custom runway {params}')
    print(f'3 Table 1 runways + 3 custom tyre models: {total} values equal bit for bit')


def case_bad_parameters(a, unzipdir, md, tmp):
    cases = [('mass', -12000.0), ('mass', float('nan')), ('mass', float('inf')), ('g', 0.0),
             ('runway', 7), ('runway', -1), ('n_wheels', 0), ('n_wheels', 5), ('tyre_model', 3),
             ('tyre_C', 0.0), ('wheel_speed_dropout', 1.0), ('v0', float('nan')), ('substeps', 0),
             ('wheel_speed_delay_periods', 101), ('sensor_seed', -1), ('tau_m', -0.005)]
    for name, value in cases:
        s = Slave(unzipdir, md)
        s.fmu.setupExperiment(startTime=0.0)
        s.fmu.enterInitializationMode()
        try:
            s.set(name, value)
            raise Failure(f'{name} = {value}: accepted')
        except FMICallException as e:
            check('status 3' in str(e), f'{name} = {value}: {e} (want fmi2Error)')
        errs = [m for st, cat, m in s.messages if st == 3]
        check(errs and name in errs[-1], f'{name} = {value}: no logged error naming it ({s.messages})')
        # the rejected value is not taken: the FMU initialises and steps with the old one
        s.fmu.exitInitializationMode()
        s.step(H)
        V = s.get_all(['V'])['V']
        check(math.isfinite(V) and 79.9 < V <= 80.0, f'{name} = {value}: after the rejection V = {V}')
        s.close()
        print(f'{name} = {value}: fmi2Error, "{errs[-1]}"')

    # calls out of order or out of range: errors, not crashes
    s = Slave(unzipdir, md)
    s.init({})
    for what, call in (
            ('parameter after initialisation', lambda: s.set('mass', 10000.0)),
            ('an output set', lambda: s.set('V', 1.0)),
            ('unknown value reference', lambda: s.fmu.setReal([10000], [1.0])),
            ('Integer reference read as Real', lambda: s.fmu.getReal([s.vr['runway'].valueReference])),
            ('step size 0', lambda: s.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.0)),
            ('step size NaN', lambda: s.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=float('nan'))),
            ('step from the wrong time', lambda: s.fmu.doStep(currentCommunicationPoint=5.0, communicationStepSize=H))):
        n = len(s.messages)
        try:
            call()
            raise Failure(f'{what}: accepted')
        except FMICallException as e:
            check('status 3' in str(e), f'{what}: {e}')
        check(len(s.messages) > n and s.messages[-1][0] == 3, f'{what}: no logged error')
        print(f'{what}: fmi2Error, "{s.messages[-1][2]}"')
    # a non-finite motor command: fmi2Warning, the EMAC holds the last command and counts it
    s.set('motor_cmd_0', 300.0)
    s.step(H)
    n = len(s.messages)
    s.fmu.setReal([s.vr['motor_cmd_0'].valueReference], [float('nan')])
    check(len(s.messages) > n and s.messages[-1][0] == 1, 'NaN command: no logged warning')
    s.step(H)
    got = s.get_all(['rejected_commands', 'V', 'pressure_0'])
    check(got['rejected_commands'] == 1.0 and math.isfinite(got['V']) and got['pressure_0'] > 0,
          f'NaN command: {got}')
    print(f'NaN motor command: fmi2Warning, held and counted ({got["rejected_commands"]:.0f})')
    # fmi2Reset: back to the start values; parameters can be set again, the run starts over
    s.fmu.reset()
    s.t = 0.0
    s.init({'v0': 40.0, 'runway': 3})
    got = s.get_all(['V', 'rejected_commands', 'pressure_0', 'mu_0'])
    check(got == {'V': 40.0, 'rejected_commands': 0.0, 'pressure_0': 0.0, 'mu_0': 0.0}, f'after fmi2Reset: {got}')
    s.step(H)
    s.close()
    print('fmi2Reset: start values back, new parameters taken')
    # a wrong GUID: fmi2Instantiate returns NULL with a logged message
    try:
        Slave(unzipdir, md, guid='{00000000-0000-0000-0000-000000000000}')
        raise Failure('wrong GUID: instantiated')
    except Failure:
        raise
    except Exception as e:
        check('instantiate' in str(e).lower(), f'wrong GUID: {e}')
    print('wrong GUID: fmi2Instantiate returns NULL')


CASES = {'model_description': case_model_description, 'simulate': case_simulate,
         'matches_plant': case_matches_plant, 'table1_runways': case_table1_runways,
         'bad_parameters': case_bad_parameters}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('case', choices=sorted(CASES))
    ap.add_argument('--fmu', required=True)
    ap.add_argument('--ref', required=True)
    ap.add_argument('--src', required=True)
    ap.add_argument('--sim')
    ap.add_argument('--sanitized', action='store_true', help='the FMU is an ASan/UBSan build')
    a = ap.parse_args()
    if not os.path.isfile(a.fmu):
        print(f'fmu_tests: {a.fmu} not built (cmake --build --preset host --target abs-plant-fmu)', file=sys.stderr)
        return 2
    tmp = tempfile.mkdtemp(prefix='abs-fmu-')
    unzipdir = extract(a.fmu, os.path.join(tmp, 'fmu'))
    md = read_model_description(unzipdir, validate=True)
    try:
        CASES[a.case](a, unzipdir, md, tmp)
    except Failure as e:
        print(f'FAIL {a.case}: {e}', file=sys.stderr)
        return 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f'PASS {a.case}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
