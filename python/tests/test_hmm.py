"""HMM train / score / viterbi against `pbdvr hmm` on the same sequences CSV."""

import numpy as np
import pytest

import pbdvr
from conftest import column, read_csv

OPTIONS = {"hmm.states": 4, "hmm.mixtures": 2, "hmm.random_seed": 3}


@pytest.fixture(scope="module")
def sequences(work):
    rng = np.random.default_rng(5)
    path = work / "seqs.csv"
    with open(path, "w") as f:
        f.write("seq,o1,o2\n")
        for k in range(3):
            t = np.linspace(0, 1, 40 + 5 * k)
            obs = np.column_stack([np.sin(3 * t), t]) + rng.normal(scale=0.05, size=(len(t), 2))
            for o in obs:
                f.write(f"s{k},{o[0]!r},{o[1]!r}\n")
    return path


@pytest.fixture(scope="module")
def trained(cli, work, sequences):
    model, conv = work / "model.json", work / "conv.csv"
    cli("hmm", "train", "--sequences", sequences, "--states", 4, "--mixtures", 2, "--seed", 3,
        "--convergence", conv, "-o", model)
    return model, conv


def test_train_writes_the_same_model(sequences, trained):
    model, conv = trained
    seqs = pbdvr.read_sequences_csv(str(sequences))
    assert seqs["ids"] == ["s0", "s1", "s2"]
    r = pbdvr.hmm_train(seqs["sequences"], OPTIONS)
    assert r["model"].to_json() == model.read_text()
    np.testing.assert_array_equal(r["loglik_history"], column(read_csv(conv), "loglik"))
    assert np.all(np.diff(r["loglik_history"]) > -1e-9)  # Baum-Welch never lowers it


def test_score_and_viterbi_equal_cli(cli, work, sequences, trained):
    model_path, _ = trained
    scores, paths = work / "scores.csv", work / "paths.csv"
    cli("hmm", "score", "--model", model_path, "--sequences", sequences, "-o", scores)
    cli("hmm", "viterbi", "--model", model_path, "--sequences", sequences, "-o", paths)
    model = pbdvr.hmm_read(str(model_path))
    assert isinstance(model, pbdvr.GmmHmm) and model.means.shape == (4, 2, 2)
    seqs = pbdvr.read_sequences_csv(str(sequences))["sequences"]
    np.testing.assert_array_equal([model.score(s) for s in seqs],
                                  column(read_csv(scores), "loglik"))
    states = np.concatenate([model.viterbi(s)[0] for s in seqs])
    np.testing.assert_array_equal(states, column(read_csv(paths), "state", int))


def test_json_roundtrip(trained):
    model = pbdvr.GmmHmm.read(str(trained[0]))
    again = pbdvr.GmmHmm.from_json(model.to_json())
    assert again.to_json() == model.to_json()
    np.testing.assert_allclose(model.transmat.sum(axis=1), 1.0)


def test_discrete_equals_cli(cli, work):
    rng = np.random.default_rng(9)
    path, model_path, scores = work / "sym.csv", work / "disc.json", work / "dscores.csv"
    seqs = [rng.integers(0, 4, size=(30, 2)) for _ in range(3)]
    with open(path, "w") as f:
        f.write("seq,a,b\n")
        for k, s in enumerate(seqs):
            for o in s:
                f.write(f"{k},{o[0]},{o[1]}\n")
    cli("hmm", "train", "--sequences", path, "--emission", "discrete", "--states", 3, "-o",
        model_path)
    cli("hmm", "score", "--model", model_path, "--sequences", path, "-o", scores)
    r = pbdvr.hmm_train(seqs, {"hmm.states": 3}, emission="discrete")
    assert r["model"].to_json() == model_path.read_text()
    np.testing.assert_array_equal([r["model"].score(s) for s in seqs],
                                  column(read_csv(scores), "loglik"))


def test_forward_brute_force():
    """log P(O) of a tiny discrete model equals the sum over every state path."""
    import itertools
    import json
    model = pbdvr.DiscreteHmm.from_json(json.dumps({
        "type": "discrete", "states": 2, "streams": 1, "symbols": [2], "prior": [0.6, 0.4],
        "transmat": [[0.7, 0.3], [0.2, 0.8]], "emissions": [[[0.9, 0.1], [0.3, 0.7]]]}))
    obs = np.array([[0], [1], [1], [0]])
    a, b, p = model.transmat, model.emissions[0], model.prior
    total = 0.0
    for path in itertools.product(range(2), repeat=len(obs)):
        pr = p[path[0]] * b[path[0], obs[0, 0]]
        for t in range(1, len(obs)):
            pr *= a[path[t - 1], path[t]] * b[path[t], obs[t, 0]]
        total += pr
    assert model.score(obs) == pytest.approx(np.log(total), rel=1e-12)
