import h5py
import numpy as np
import obspy
import pyasdf
import pytest
from bpm_analysis import seismo
from obspy import UTCDateTime
from obspy.io.quakeml.core import _validate as validate_quakeml
from obspy.io.stationxml.core import validate_stationxml

DT = 1.234567e-8          # s: about 81 MHz, a sample interval that is no round number
T0 = 3.21234567e-5        # s: the first sample's time, not on a microsecond
N = 300
NAMES = ("axis_000", "axis_001", "single")  # R0001, R0002, R0003 in the order of their names
TENSORS = np.array([[1.0e3, -2.0e3, 3.0e3, 4.0e2, -5.0e2, 6.0e2],
                    [-7.0e2, 8.0e2, -9.0e2, -1.1e3, 1.2e3, -1.3e3]])
LOCATIONS = np.array([[1.5e-3, -2.5e-3, 4.0e-3], [-3.0e-4, 7.0e-4, -1.2e-3]])
T_START = np.array([3.3e-5 + 1.7e-9, 3.45e-5 + 3.3e-9])


def write_run(path, status="complete", receivers=True, events=True):
    """A run file in the solver's layout: receivers axis_000, axis_001 (velocity and displacement) and
    single (velocity only, given by ball id), and two acoustic-emission events."""
    rng = np.random.default_rng(7)
    with h5py.File(path, "w") as f:
        f.attrs["status"] = np.bytes_(status)
        f.create_group("provenance").attrs["scene"] = np.bytes_("[run]\nseed = 1\n")
        if receivers:
            g = f.create_group("receivers")
            g.attrs["sample_interval"] = DT
            g.attrs["interval_steps"] = np.int64(3)
            g.attrs["count"] = np.int64(len(NAMES))
            g.attrs["units_time"] = np.bytes_("s")
            g["time"] = T0 + DT * np.arange(N)
            for k, name in enumerate(reversed(NAMES)):  # written out of order
                r = g.create_group(name)
                r["time"] = g["time"]  # a hard link, as the solver writes it
                r["velocity"] = rng.normal(scale=1e-3, size=(N, 3))
                if name != "single":
                    r["displacement"] = rng.normal(scale=1e-9, size=(N, 3))
                r.attrs["ball"] = np.int64(100 + k)
                r.attrs["position"] = rng.uniform(-5e-3, 5e-3, 3)
                r.attrs["requested_position"] = np.full(3, np.nan) if name == "single" else r.attrs["position"] + 1e-5
                r.attrs["array"] = np.bytes_("single" if name == "single" else "axis")
                r.attrs["units_velocity"] = np.bytes_("m/s")
                r.attrs["units_displacement"] = np.bytes_("m")
        if events:
            e = f.create_group("events")
            m0 = np.sqrt(0.5 * (np.sum(TENSORS[:, :3] ** 2, axis=1) + 2 * np.sum(TENSORS[:, 3:] ** 2, axis=1)))
            columns = dict(t_start=T_START, t_end=T_START + 4e-7, step=np.array([2600, 2800]), location=LOCATIONS,
                           tensor=TENSORS, M0=m0, Mw=2 / 3 * np.log10(m0) - 6.0, cracks=np.array([3, 5]))
            for k, v in columns.items():
                e[k] = v
    return path


def h5_receivers(path):
    with h5py.File(path, "r") as f:
        g = f["receivers"]
        return {name: (g[name]["velocity"][:], g[name]["displacement"][:] if "displacement" in g[name] else None,
                       g[name].attrs["position"]) for name in NAMES}


COMPONENT_AXIS = {"Z": 2, "N": 1, "E": 0}


def expected(path):
    """(seed id, values, position) of every channel the run should give, from the HDF5 arrays."""
    h5 = h5_receivers(path)
    out = []
    for i, name in enumerate(NAMES):
        v, d, pos = h5[name]
        for instrument, values in (("H", v), ("X", d)):
            if values is not None:
                out += [(f"BP.R{i + 1:04d}..J{instrument}{c}", values[:, a], pos) for c, a in COMPONENT_AXIS.items()]
    return out


START_NS = round(T0 * 1e9)  # epoch 1970-01-01 + T0, to the nanosecond


def test_read_receivers_returns_the_arrays_in_name_order(tmp_path):
    p = write_run(tmp_path / "run.h5")
    rec = seismo.read_receivers(p)
    h5 = h5_receivers(p)
    assert [r.name for r in rec.receivers] == list(NAMES)
    assert rec.sample_interval == DT and rec.interval_steps == 3 and np.array_equal(rec.time, T0 + DT * np.arange(N))
    for r in rec.receivers:
        v, d, pos = h5[r.name]
        assert np.array_equal(r.velocity, v) and np.array_equal(r.position, pos)
        assert (r.displacement is None) == (r.name == "single")
        assert r.displacement is None or np.array_equal(r.displacement, d)
    single = rec.receivers[2]
    assert single.ball == 100 and single.array == "single" and np.all(np.isnan(single.requested_position))


def test_to_stream_codes_rate_start_coordinates_and_values(tmp_path):
    p = write_run(tmp_path / "run.h5")
    st = seismo.to_stream(p)
    disp = seismo.to_stream(p, "displacement")
    exp = expected(p)
    got = {tr.id: tr for tr in st + disp}
    assert [tr.id for tr in st] + [tr.id for tr in disp] == [e[0] for e in exp if e[0][-2] == "H"] + \
        [e[0] for e in exp if e[0][-2] == "X"]
    for sid, values, pos in exp:
        tr = got[sid]
        assert tr.data.dtype == np.float64 and np.array_equal(tr.data, values)
        assert tr.stats.sampling_rate == 1 / DT and tr.stats.delta == pytest.approx(DT, rel=1e-15)
        assert tr.stats.starttime.ns == START_NS and tr.stats.location == ""
        c = tr.stats.coordinates
        assert (c.x, c.y, c.z) == tuple(pos) and c.elevation == pos[2]
        assert (c.latitude, c.longitude) == (pos[1] / 111195.0, pos[0] / 111195.0)
    assert {tr.stats.bpm.name for tr in st.select(station="R0003")} == {"single"}
    assert st.select(station="R0002")[0].stats.bpm.ball == 101
    later = seismo.to_stream(p, epoch=UTCDateTime(2020, 1, 1))
    assert later[0].stats.starttime.ns == UTCDateTime(2020, 1, 1).ns + START_NS
    with pytest.raises(ValueError, match="quantity"):
        seismo.to_stream(p, "acceleration")


def test_band_codes_follow_the_sampling_rate():
    assert [seismo._band(r) for r in (1e8, 5000.0, 4999.0, 1000.0, 500.0, 100.0, 20.0)] == list("JJFFCHB")
    with pytest.raises(ValueError):
        seismo._band(5.0)


def test_written_files_read_back_with_obspy_and_pyasdf(tmp_path):
    p = write_run(tmp_path / "run.h5")
    w = seismo.write_files(p, tmp_path / "out")
    exp = expected(p)

    # MiniSEED (FLOAT64): exact values; start times to 1 us (MiniSEED 2) and the rate as float32,
    # so the last sample's time also agrees within 1 us + one sample.
    ms = obspy.read(str(tmp_path / "out" / "*.mseed"))
    assert len(w["mseed"]) == 3 and sorted(tr.id for tr in ms) == sorted(e[0] for e in exp)
    for sid, values, _ in exp:
        tr = ms.select(id=sid)[0]
        assert tr.stats.mseed.encoding == "FLOAT64" and np.array_equal(tr.data, values)
        assert abs(tr.stats.starttime.ns - START_NS) <= 1000
        assert tr.stats.sampling_rate == pytest.approx(1 / DT, rel=1e-7)
        assert abs(tr.stats.endtime.ns - (START_NS + (N - 1) * DT * 1e9)) <= 1000 + DT * 1e9

    # StationXML: schema-valid; codes, orientation, rate, the mapped and the exact local coordinates, units.
    assert validate_stationxml(str(w["stationxml"]))[0]
    inv = obspy.read_inventory(str(w["stationxml"]))
    rec = seismo.read_receivers(p)
    assert [s.code for s in inv[0]] == ["R0001", "R0002", "R0003"]
    for s, r in zip(inv[0], rec.receivers):
        assert s.site.name == r.name and int(s.extra.ball.value) == r.ball
        assert [float(s.extra[k].value) for k in "xyz"] == list(r.position)
        assert (s.latitude, s.longitude, s.elevation) == (r.position[1] / 111195.0, r.position[0] / 111195.0,
                                                          r.position[2])
        assert len(s) == (3 if r.name == "single" else 6)
        for ch in s:
            assert ch.sample_rate == 1 / DT
            assert (ch.azimuth, ch.dip) == {"Z": (0, -90), "N": (0, 0), "E": (90, 0)}[ch.code[2]]
            assert ch.response.instrument_sensitivity.input_units == {"H": "M/S", "X": "M"}[ch.code[1]]
    assert {sid for sid, _, _ in exp} == {ch_id for ch_id in inv.get_contents()["channels"]}

    # QuakeML: schema-valid; origins, magnitudes and moment tensors; the file holds origin times to the nanosecond,
    # obspy reads them to 1 us, the extra t_start is exact.
    assert validate_quakeml(str(w["quakeml"]))
    text = w["quakeml"].read_text()
    cat = obspy.read_events(str(w["quakeml"]))
    assert len(cat) == 2
    with h5py.File(p, "r") as f:
        m0, mw = f["events/M0"][:], f["events/Mw"][:]
    for k, ev in enumerate(cat):
        o = ev.preferred_origin()
        t_ns = round(T_START[k] * 1e9)
        assert str(UTCDateTime(ns=t_ns, precision=9)) in text and abs(o.time.ns - t_ns) <= 1000
        assert float(o.extra.t_start.value) == T_START[k]
        x, y, z = LOCATIONS[k]
        assert (o.latitude, o.longitude, o.depth) == (y / 111195.0, x / 111195.0, -z)
        assert [float(o.extra[c].value) for c in "xyz"] == [x, y, z]
        assert ev.preferred_magnitude().mag == mw[k] and ev.preferred_magnitude().magnitude_type == "Mw"
        mt = ev.preferred_focal_mechanism().moment_tensor
        assert mt.scalar_moment == m0[k]
        np.testing.assert_allclose(seismo.tensor_components(mt.tensor), TENSORS[k], rtol=1e-9)
        assert mt.source_time_function.duration == pytest.approx(4e-7, rel=1e-9)
        assert int(ev.extra.cracks.value) == (3, 5)[k]

    # ASDF: waveforms with start times to the nanosecond and float64 rates, the inventory, the catalogue.
    with pyasdf.ASDFDataSet(str(w["asdf"]), mode="r") as ds:
        for sid, values, _ in exp:
            net, sta, _, cha = sid.split(".")
            tr = ds.waveforms[f"{net}.{sta}"]["velocity" if cha[1] == "H" else "displacement"].select(channel=cha)[0]
            assert np.array_equal(tr.data, values) and tr.stats.starttime.ns == START_NS
            assert tr.stats.sampling_rate == 1 / DT
        assert ds.waveforms["BP.R0003"].get_waveform_tags() == ["velocity"]
        assert ds.waveforms["BP.R0001"].StationXML[0][0].site.name == "axis_000"
        assert len(ds.events) == 2
        np.testing.assert_allclose(seismo.tensor_components(ds.events[1].focal_mechanisms[0].moment_tensor.tensor),
                                   TENSORS[1], rtol=1e-9)


def test_tensor_mapping_is_the_rotation_to_up_south_east():
    # rows: unit vectors r = up, t = south, p = east in x, y, z = east, north, up (Aki & Richards Box 4.4)
    rot = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
    for m in TENSORS:
        full = np.array([[m[0], m[3], m[4]], [m[3], m[1], m[5]], [m[4], m[5], m[2]]])
        s = rot @ full @ rot.T
        t = obspy.core.event.Tensor(m_rr=s[0, 0], m_tt=s[1, 1], m_pp=s[2, 2], m_rt=s[0, 1], m_rp=s[0, 2], m_tp=s[1, 2])
        np.testing.assert_allclose(seismo.tensor_components(t), m, rtol=1e-12)


def test_catalog_maps_the_tensor_as_documented(tmp_path):
    cat = seismo.catalog(write_run(tmp_path / "run.h5"))
    t = cat[0].focal_mechanisms[0].moment_tensor.tensor
    mxx, myy, mzz, mxy, mxz, myz = TENSORS[0]
    assert (t.m_rr, t.m_tt, t.m_pp, t.m_rt, t.m_rp, t.m_tp) == (mzz, myy, mxx, -myz, mxz, -mxy)
    assert len(seismo.catalog(write_run(tmp_path / "quiet.h5", events=False))) == 0


def test_refuses_a_file_without_receivers_or_an_incomplete_run(tmp_path):
    with pytest.raises(ValueError, match=r"none\.h5.*no /receivers"):
        seismo.read_receivers(write_run(tmp_path / "none.h5", receivers=False))
    running = write_run(tmp_path / "running.h5", status="running")
    for call in (seismo.read_receivers, seismo.to_stream, seismo.inventory, seismo.catalog):
        with pytest.raises(ValueError, match=r"running\.h5.*not complete"):
            call(running)


def test_refuses_a_wrong_count_or_non_uniform_times(tmp_path):
    p = write_run(tmp_path / "count.h5")
    with h5py.File(p, "a") as f:
        f["receivers"].attrs["count"] = np.int64(4)
    with pytest.raises(ValueError, match="count 4 but 3 receivers"):
        seismo.read_receivers(p)
    p = write_run(tmp_path / "gap.h5")
    with h5py.File(p, "a") as f:
        f["receivers/time"][-1] += 0.2 * DT
    with pytest.raises(ValueError, match="not uniform"):
        seismo.read_receivers(p)


# Pickers: a Ricker wavelet (1.8 MHz, sampled at 10 ns) in a record and the same wavelet delayed by a
# non-integer number of samples. "Noise-free" data are exactly zero outside the wavelet's +-1.5
# periods, as a ball at rest before the wave reaches it; weakly noisy data add Gaussian noise of
# 0.1 % of the peak. The onset pickers (STA/LTA, AIC) then move with the noise where the emergent
# wavelet leaves it: over 30 noise draws their delays were off by up to 2.4 and 4.6 samples (peak
# 0.15, xcorr 0.004), hence their wider bounds in noise.
F, D = 1.8e6, 1e-8
DELAY = 523.37 * D


def ricker(n, centre, noise=0.0, seed=0):
    t = np.arange(n) * D - centre
    a = (np.pi * F * t) ** 2
    w = np.where(np.abs(t) <= 1.5 / F, (1 - 2 * a) * np.exp(-a), 0.0)
    return w + noise * np.random.default_rng(seed).normal(size=n)


def delay_errors(noise, seed):
    """|picked - true delay| [samples] of each picker, from a source record and a delayed record."""
    source, delayed = ricker(2000, 400 * D, noise, 2 * seed), ricker(2000, 400 * D + DELAY, noise, 2 * seed + 1)
    tr = obspy.Trace(delayed, header=dict(delta=D))
    onset = [seismo.pick_sta_lta(x, D) for x in (source, delayed)]
    aic = [seismo.pick_aic(x, D, window=(t - 150 * D, t + 20 * D)) for x, t in zip((source, delayed), onset)]
    picked = dict(peak=seismo.pick_peak(tr) - seismo.pick_peak(source, D), sta_lta=onset[1] - onset[0],
                  aic=aic[1] - aic[0], xcorr=seismo.pick_xcorr(tr, ricker(800, 400 * D)))
    return {k: abs(v - DELAY) / D for k, v in picked.items()}


def test_pickers_recover_a_known_delay_in_noise_free_data():
    err = delay_errors(0.0, 0)
    assert err["peak"] <= 1 and err["sta_lta"] <= 1 and err["aic"] <= 1 and err["xcorr"] <= 0.1
    delayed = ricker(2000, 400 * D + DELAY)
    first = np.flatnonzero(delayed)[0]  # the first sample the wave reaches
    assert seismo.pick_sta_lta(delayed, D) == first * D and seismo.pick_aic(delayed, D) == (first - 1) * D
    assert abs(seismo.pick_peak(delayed, D) - (400 * D + DELAY)) <= 0.1 * D
    two = 0.6 * ricker(2000, 400 * D) + ricker(2000, 900 * D)  # the first major peak, not the largest
    assert abs(seismo.pick_peak(two, D) - 400 * D) <= D
    assert abs(seismo.pick_xcorr(ricker(2000, 400 * D + DELAY), ricker(800, 400 * D), D) - DELAY) <= 0.1 * D


def test_pickers_recover_a_known_delay_in_weak_noise():
    err = [delay_errors(1e-3, seed) for seed in range(10)]
    assert max(e["peak"] for e in err) <= 1 and max(e["xcorr"] for e in err) <= 0.1
    assert max(e["sta_lta"] for e in err) <= 3 and max(e["aic"] for e in err) <= 5


def test_pickers_refuse_bad_input():
    with pytest.raises(ValueError, match="delta"):
        seismo.pick_peak(np.ones(10))
    with pytest.raises(ValueError, match="STA/LTA"):
        seismo.pick_sta_lta(np.ones(500), D)
    with pytest.raises(ValueError, match="different intervals"):
        seismo.pick_xcorr(obspy.Trace(np.ones(10), header=dict(delta=D)),
                          obspy.Trace(np.ones(5), header=dict(delta=2 * D)))


def test_fit_speed_on_exact_times():
    d = np.array([0.014, 0.015, 0.016, 0.017, 0.018, 0.019])
    fit = seismo.fit_speed(d, 1.5e-5 + d / 4747.0)
    assert fit.speed == pytest.approx(4747.0, rel=1e-9) and fit.spread == pytest.approx(0.0, abs=1e-6)
    scattered = seismo.fit_speed([0.0, 1.0, 2.0], [0.0, 1.0, 3.0])  # pairwise speeds 1, 2/3, 1/2
    assert scattered.speed == pytest.approx(9 / 14)  # sum (t - 4/3)(d - 1) / sum (t - 4/3)^2 = 3 / (14/3)
    assert scattered.spread == pytest.approx(np.std([1.0, 2 / 3, 0.5], ddof=1))
