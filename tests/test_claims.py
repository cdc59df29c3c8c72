"""One test per claim of the paper: agreeing claims agree, recorded departures still depart."""

import pytest

from tactstiff import claims, io, pipeline
from tactstiff.__main__ import main

IDS = [c.id for c in claims.CLAIMS]


@pytest.mark.parametrize("claim_id", IDS)
def test_claim(claim_id):
    (e,) = claims.evaluate([claims.claim(claim_id)])
    c = e.claim
    detail = f"{c.quantity}: paper {c.paper}; computed {e.text}; criterion {c.criterion.text}"
    if c.departure:
        assert not e.passes, f"recorded departure now agrees, update the claim: {detail}"
    else:
        assert e.passes, f"claim no longer agrees: {detail}"
    assert e.as_expected


def test_registry_is_well_formed():
    assert len(IDS) >= 20
    assert len(set(IDS)) == len(IDS)
    for c in claims.CLAIMS:
        assert c.section and c.quantity and c.paper and c.how
        assert c.criterion.text


def test_verdicts():
    ok = claims.Claim("x", "2", "q", "p", claims.below(1.0), lambda: claims.Value(0.5, "0.5"), "h")
    bad = claims.Claim("y", "2", "q", "p", claims.below(1.0), lambda: claims.Value(2.0, "2"), "h")
    dep = claims.Claim(
        "z",
        "2",
        "q",
        "p",
        claims.below(1.0),
        lambda: claims.Value(2.0, "2"),
        "h",
        departure="cause",
    )
    verdicts = [e.verdict for e in claims.evaluate([ok, bad, dep])]
    assert verdicts == ["agrees", "FAILS", "departs"]
    assert "departs: cause" in claims.markdown(claims.evaluate([dep]))


def test_criteria_state_their_bounds():
    assert claims.within(14.0, 1.0, "deg").text == "|x − 14| ≤ 1 deg"
    assert claims.between(15, 20, "deg").text == "15 ≤ x ≤ 20 deg"
    assert claims.below(lambda: 0.64, "deg", "worst", "the chamfer").text == (
        "worst < the chamfer (0.64 deg)"
    )
    assert claims.above(0.99).text == "x > 0.99"
    assert claims.within(0.0, 0.5).test(-0.4) and not claims.within(0.0, 0.5).test(0.6)


def test_unknown_claim_is_a_clear_error():
    with pytest.raises(ValueError, match="unknown claim 'nope'"):
        claims.claim("nope")


def test_readme_table_is_the_registry():
    readme = (io.ROOT / "README.md").read_text(encoding="utf-8")
    assert pipeline.readme_table(readme) == claims.markdown(), (
        "README.md's claims table differs from tactstiff.claims: run `make readme`"
    )


def test_cli_prints_the_claims(capsys):
    assert main(["claims"]) == 0
    out = capsys.readouterr().out
    assert out.count("Sec. ") >= 20 and "claims:" in out.splitlines()[-1]
    assert main(["claims", "--markdown"]) == 0
    table = capsys.readouterr().out
    assert table == pipeline.readme_table((io.ROOT / "README.md").read_text(encoding="utf-8"))


SEC5_BOX = (
    "sec5.1-settled-tilt",
    "sec5.1-fig5-error-persists",
    "sec5.1-fig6-upright",
    "sec5.2-rate-order-25hz",
    "sec5.2-rate-order-100hz",
    "sec5.2-model-rate-free",
    "sec5.2-faster-sensor-stiffer",
    "sec5.2-filtered-lowest",
    "sec5.2-tactile-succeeds",
)


def test_every_sec5_headline_claim_says_whether_it_survives_the_box():
    for claim_id in SEC5_BOX:
        text = claims.claim(claim_id).box()
        assert text.split(":")[0] in {
            "holds everywhere",
            "holds for a sub-range",
            "fails everywhere",
        }
        assert " points" in text, text


def test_the_committed_sensitivity_study_is_of_the_current_box():
    from tactstiff import sensitivity

    study = io.read_sensitivity()
    assert study is not None, "run `make sensitivity`"
    assert set(study["box"]) == {sensitivity.key(a) for a in sensitivity.box()}
    assert set(study["headlines"]) == set(sensitivity.HEADLINES)
    # the stick spring carries (b) at 200 Hz, as the departure's cause says
    assert study["headlines"]["kmax_b_200"]["top"][0] == "SIMULATION.tangential_stiffness"


def test_the_kept_evaluations_are_the_computed_ones():
    """evaluate_all() (kept on disk for the overview notebook and the README) gives the same
    texts and verdicts as evaluate(), whether computed or read back from its file."""
    from tactstiff import codegen

    fresh = [(e.claim.id, e.text, e.verdict) for e in claims.evaluate()]
    kept = [(e.claim.id, e.text, e.verdict) for e in claims.evaluate_all()]
    path = codegen.result_cache_path("claims")
    assert path is None or path.is_file()  # written beside the derivations
    claims._evaluate_all.cache_clear()  # the next call reads the file back
    read_back = [(e.claim.id, e.text, e.verdict) for e in claims.evaluate_all()]
    assert kept == fresh and read_back == fresh
