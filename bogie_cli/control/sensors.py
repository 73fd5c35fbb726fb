"""Sensor model for the controller signals: pure delay, seeded white noise, first-order low-pass.

A sensor is sampled once per controller step h (the engine step). Its parameter row
(``SN_*`` columns) and state row (``SS_*`` columns, then the delay ring buffer) are plain float
arrays so they can live in an engine's element block and state vector. The measured value is

    m_k = LP[ x_(k - d) + sigma n_k ]

with d = ``SN_DELAY_STEPS`` samples of pure delay (the delay time divided by h, rounded), n_k a
standard normal draw, and LP the exact discretisation of the first-order low-pass
tau m' + m = input for an input held over the step: m_k = m_(k-1) + (1 - exp(-h/tau))
(input_k - m_(k-1)); tau = 0 passes the input through.

The noise is counter-based (SplitMix64 of the seed, the channel and the sample index, then
Box-Muller), so a draw depends only on (seed, channel, k): a run is bitwise reproducible in any
process and after a restart, and no random-generator object lives inside the time loop.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, uint64

# Parameter columns.
SN_DELAY_STEPS, SN_NOISE_STD, SN_LOWPASS_TAU, SN_SEED, SN_CHANNEL = 0, 1, 2, 3, 4
N_SENSOR_PARAMS = 5

# State columns; the ring buffer of length SN_DELAY_STEPS follows.
SS_COUNT, SS_FILTERED, SS_PRIMED = 0, 1, 2
N_SENSOR_HEADER = 3


def sensor_parameters(delay: float, step: float, noise_std: float = 0.0,
                      lowpass_time_constant: float = 0.0, seed: int = 0,
                      channel: int = 0) -> np.ndarray:
    """Parameter row of a sensor.

    Parameters
    ----------
    delay : float
        Pure delay [s]; rounded to a whole number of controller steps.
    step : float
        Controller (engine) step h [s].
    noise_std : float
        Standard deviation of the additive white noise per sample [signal unit].
    lowpass_time_constant : float
        Time constant tau of the first-order low-pass, 0 for none [s].
    seed : int
        Seed of the noise (from the input file) [1].
    channel : int
        Index of this sensor among those sharing the seed (independent streams) [1].
    """
    p = np.zeros(N_SENSOR_PARAMS)
    p[SN_DELAY_STEPS] = float(int(round(delay / step)))
    p[SN_NOISE_STD] = noise_std
    p[SN_LOWPASS_TAU] = lowpass_time_constant
    p[SN_SEED] = float(seed)
    p[SN_CHANNEL] = float(channel)
    return p


def sensor_state_size(params: np.ndarray) -> int:
    """Length of the state row of a sensor (header plus the delay buffer) [1]."""
    return N_SENSOR_HEADER + int(params[SN_DELAY_STEPS])


# (the engine calls these in its time loop: no reference counting, see control.dampers)
@njit(cache=True, _nrt=False)
def _splitmix64(x):
    x = x + uint64(0x9E3779B97F4A7C15)
    x = (x ^ (x >> uint64(30))) * uint64(0xBF58476D1CE4E5B9)
    x = (x ^ (x >> uint64(27))) * uint64(0x94D049BB133111EB)
    return x ^ (x >> uint64(31))


@njit(cache=True, _nrt=False)
def _uniform(seed, channel, k, which):
    key = _splitmix64(uint64(seed) * uint64(0x100000001B3) + uint64(channel))
    x = _splitmix64(key ^ (uint64(k) * uint64(2) + uint64(which)))
    # 53 high bits give a double in (0, 1); the half offset keeps log() finite
    return ((x >> uint64(11)) + 0.5) * (1.0 / 9007199254740992.0)


@njit(cache=True, _nrt=False)
def standard_normal(seed, channel, k):
    """Standard normal draw number k of a (seed, channel) stream (Box-Muller) [1]."""
    u1 = _uniform(seed, channel, k, 0)
    u2 = _uniform(seed, channel, k, 1)
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


@njit(cache=True, _nrt=False)
def sensor_measure(params, state, value, h):
    """Feed one sample to a sensor and return its measured value.

    Parameters
    ----------
    params : numpy.ndarray
        Sensor parameter row (``SN_*``).
    state : numpy.ndarray
        Sensor state row (header, then the delay buffer), updated in place; all zeros at start.
    value : float
        True value of the signal at this sample [signal unit].
    h : float
        Controller step [s].

    Returns
    -------
    float
        Measured value [signal unit].
    """
    k = int(state[SS_COUNT])
    nd = int(params[SN_DELAY_STEPS])
    if nd > 0:
        slot = N_SENSOR_HEADER + k % nd
        if k < nd:
            # before the first delayed sample arrives the sensor holds the first value
            if k == 0:
                for i in range(nd):
                    state[N_SENSOR_HEADER + i] = value
        delayed = state[slot]
        state[slot] = value
    else:
        delayed = value
    sigma = params[SN_NOISE_STD]
    if sigma > 0.0:
        delayed += sigma * standard_normal(int(params[SN_SEED]), int(params[SN_CHANNEL]), k)
    tau = params[SN_LOWPASS_TAU]
    if tau > 0.0:
        if state[SS_PRIMED] == 0.0:
            state[SS_FILTERED] = delayed
            state[SS_PRIMED] = 1.0
        else:
            state[SS_FILTERED] += (1.0 - math.exp(-h / tau)) * (delayed - state[SS_FILTERED])
        out = state[SS_FILTERED]
    else:
        out = delayed
    state[SS_COUNT] = k + 1
    return out
