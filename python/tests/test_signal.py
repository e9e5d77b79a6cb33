"""Equalization, STFT and vector quantization against NumPy references."""

import numpy as np
import pytest

import pbdvr


def test_stft_equals_numpy_fft():
    rng = np.random.default_rng(0)
    x = rng.normal(size=159)
    s = pbdvr.stft(x)  # window 20, hop 10, FFT 30 (thesis defaults)
    w = np.hamming(20)
    frames = [x[f * 10:f * 10 + 20] * w for f in range((159 - 20) // 10 + 1)]
    want = np.abs(np.fft.rfft(frames, n=30, axis=1))
    assert s.shape == want.shape == (14, 16)
    np.testing.assert_allclose(s, want, rtol=1e-10, atol=1e-12)


def test_equalize_methods():
    rng = np.random.default_rng(1)
    demos = [np.cumsum(rng.normal(size=(n, 3)), axis=0) for n in (40, 55, 70)]
    r = pbdvr.equalize(demos, {"equalize.method": "random", "equalize.random_seed": 4})
    assert r["length"] == 40 and all(d.shape == (40, 3) for d in r["demos"])
    for d, k, src in zip(r["demos"], r["kept_indices"], demos):
        np.testing.assert_array_equal(d, src[k])  # a subset of the samples, order kept
        assert k[0] == 0 and k[-1] == len(src) - 1
    a = pbdvr.equalize(demos, {"equalize.method": "arclength", "equalize.target_length": 2})
    for d, src in zip(a["demos"], demos):
        np.testing.assert_array_equal(d, src[[0, -1]])


def test_codebook_and_quantize():
    rng = np.random.default_rng(2)
    centres = np.array([[0.0, 0.0], [5.0, 5.0], [10.0, 0.0]])
    pts = np.vstack([c + rng.normal(scale=0.1, size=(30, 2)) for c in centres])
    r = pbdvr.train_codebook(pts, {"vq.codebook_size": 3})
    order = np.argsort(np.linalg.norm(centres, axis=1))  # canonical order: increasing norm
    np.testing.assert_allclose(r["codewords"], centres[order], atol=0.1)
    np.testing.assert_array_equal(pbdvr.quantize(r["codewords"], pts), r["labels"])
    # Brute-force nearest code word.
    d = np.linalg.norm(pts[:, None] - r["codewords"][None], axis=2)
    np.testing.assert_array_equal(r["labels"], np.argmin(d, axis=1))


def test_spectral_symbols_shapes():
    rng = np.random.default_rng(3)
    demos = [np.cumsum(rng.normal(size=(100, 3)), axis=0) for _ in range(4)]
    r = pbdvr.spectral_symbols(demos, {"vq.codebook_size": 8})
    assert len(r["codebooks"]) == 3 and all(c.shape == (8, 16) for c in r["codebooks"])
    assert all(s.shape == (9, 3) and s.max() < 8 for s in r["symbols"])
    assert all(s.shape == (9, 48) for s in r["spectra"])
