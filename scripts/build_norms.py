"""Rebuild app/grammar/data/norms.csv from the collected anthropometry (kept for provenance).

Usage: python scripts/build_norms.py PATH/TO/anthropometry > app/grammar/data/norms.csv

Every measured row is copied from norms_table.csv (mean, SD, n, method, source, status).
Where the table has a mean but no SD, the SD is derived from the coefficient of variation of
the same measurement in the 3D Facial Norms (European-American, age 22 fit) data, and the
row says so. Where no norm exists for the paper's population, the value is derived from a
stated relation or another published figure, and marked derived or inferred.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

FARKAS = "North American White (Farkas)"
DFN = "European-American (3DFN, Weinberg 2016)"
PROFILES = {"F": "naw-18-25-female", "M": "naw-18-25-male"}
COLUMNS = ["profile", "measurement", "mean_mm", "sd_mm", "unit", "n", "method", "kind", "status", "source", "derivation"]


def load(folder: Path) -> list[dict[str, str]]:
    with open(folder / "norms_table.csv", newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def find(rows: list[dict[str, str]], measurement: str, sex: str, ethnicity: str) -> dict[str, str]:
    hits = [r for r in rows if r["measurement"] == measurement and r["sex"] == sex and r["ethnicity"] == ethnicity]
    if not hits:
        raise KeyError(f"{measurement} {sex} {ethnicity}")
    return hits[0]


def cv(rows: list[dict[str, str]], measurement: str, sex: str, ethnicity: str = DFN) -> float:
    r = find(rows, measurement, sex, ethnicity)
    return float(r["sd_mm"]) / float(r["mean_mm"])


def measured(rows, key, sex, name, ethnicity=FARKAS, sd_from=None):
    r = find(rows, key, sex, ethnicity)
    mean = float(r["mean_mm"])
    derivation = ""
    if r["sd_mm"]:
        sd = float(r["sd_mm"])
        kind = "measured"
    else:
        metric, metric_sex, metric_eth = sd_from
        ratio = cv(rows, metric, metric_sex, metric_eth)
        sd = round(mean * ratio, 2)
        kind = "measured-sd-derived"
        derivation = (f"SD not published; {ratio:.4f} x mean, the coefficient of variation of "
                      f"{metric} ({metric_sex}) in {metric_eth}")
    return row(sex, name, mean, sd, r["n"], r["method"], kind, r["status"], r["source"], derivation)


def row(sex, name, mean, sd, n, method, kind, status, source, derivation):
    return {"profile": PROFILES[sex], "measurement": name, "mean_mm": f"{mean:.2f}", "sd_mm": f"{sd:.2f}", "unit": "mm",
            "n": n, "method": method, "kind": kind, "status": status, "source": source, "derivation": derivation}


def build(rows: list[dict[str, str]]) -> list[dict[str, str]]:
    out = []
    for sex in ("F", "M"):
        add = out.append
        add(measured(rows, "en-en", sex, "en_en"))
        add(measured(rows, "en-ex", sex, "en_ex"))
        add(measured(rows, "ex-ex", sex, "ex_ex", sd_from=("ex-ex", sex, DFN)))
        add(measured(rows, "al-al", sex, "al_al"))
        add(measured(rows, "ch-ch", sex, "ch_ch"))
        add(measured(rows, "n-sn", sex, "n_sn"))
        add(measured(rows, "sn-sto", sex, "sn_sto", sd_from=("sn-sto", "M", FARKAS)))
        add(measured(rows, "sn-gn (sn-me)", sex, "sn_gn"))
        add(measured(rows, "n-gn", sex, "n_gn", sd_from=("n-gn", sex, DFN)))
        add(measured(rows, "ls-sto", sex, "ls_sto", sd_from=("ls-sto (ls-sts)", sex, DFN)))
        add(measured(rows, "zy-zy", sex, "zy_zy", sd_from=("zy-zy", sex, DFN)))
        niosh = "US workers White (NIOSH 2003)"
        ansur = "US Army White (ANSUR II 2012)"
        add(measured(rows, "nasal root breadth (~mf-mf?)", sex, "mf_mf", ethnicity=niosh))
        out[-1]["derivation"] = "NIOSH nasal root breadth (caliper) taken as mf-mf; no Farkas NAW value found"
        add(measured(rows, "ft-ft (minimum frontal breadth)", sex, "ft_ft", ethnicity=niosh))
        out[-1]["derivation"] = "caliper minimum frontal breadth (same method as Farkas); no Farkas NAW value found"
        add(measured(rows, "eu-eu", sex, "eu_eu", ethnicity=ansur))
        add(measured(rows, "IPD (pupil-pupil)", sex, "ipd", ethnicity=ansur))
        add(measured(rows, "t to vertex height", sex, "v_t", ethnicity=ansur))
        out.extend(sex_specific(rows, sex))
        out.append(brow_height(rows, sex))
    return out


def sex_specific(rows, sex):
    """Rows whose Farkas value exists for one sex only, or not at all."""
    hk = "Hong Kong Chinese"
    hk_ps = {s: (float(find(rows, "ps-pi (right)", s, hk)["mean_mm"]) + float(find(rows, "ps-pi (left)", s, hk)["mean_mm"])) / 2
             for s in "MF"}
    hk_sd = {s: (float(find(rows, "ps-pi (right)", s, hk)["sd_mm"]) + float(find(rows, "ps-pi (left)", s, hk)["sd_mm"])) / 2
             for s in "MF"}
    f_ps = find(rows, "ps-pi", "F", FARKAS)
    f_li = find(rows, "sto-li", "F", FARKAS)
    dfn_li = {s: float(find(rows, "sto-li (li-sti)", s, DFN)["mean_mm"]) for s in "MF"}
    out = []
    if sex == "F":
        ps = float(f_ps["mean_mm"])
        out.append(row("F", "ps_pi", ps, round(ps * hk_sd["F"] / hk_ps["F"], 2), f_ps["n"], f_ps["method"],
                       "measured-sd-derived", f_ps["status"], f_ps["source"],
                       "SD not published; CV of ps-pi in Hong Kong Chinese women (Jayaratne 2013, both eyes)"))
        li = float(f_li["mean_mm"])
        out.append(row("F", "sto_li", li, round(li * cv(rows, "sto-li (li-sti)", "F"), 2), f_li["n"], f_li["method"],
                       "measured-sd-derived", f_li["status"], f_li["source"],
                       "SD not published; CV of sto-li in the 3D Facial Norms (F)"))
        tr_gn = float(find(rows, "tr-gn", "F", FARKAS)["mean_mm"])
        n_gn = float(find(rows, "n-gn", "F", FARKAS)["mean_mm"])
        m_trn = find(rows, "tr-n", "M", FARKAS)
        out.append(row("F", "tr_n", tr_gn - n_gn, round((tr_gn - n_gn) * float(m_trn["sd_mm"]) / float(m_trn["mean_mm"]), 2),
                       "200", "caliper", "derived", "VERIFIED-secondary (derived)", find(rows, "tr-gn", "F", FARKAS)["source"],
                       "no female tr-n row: Farkas NAW female tr-gn 172.5 minus n-gn 111.8; SD from the male tr-n CV"))
        go = find(rows, "go-go", "F", FARKAS)
        out.append(row("F", "go_go", float(go["mean_mm"]), round(float(go["mean_mm"]) * cv(rows, "go-go", "F"), 2), go["n"],
                       go["method"], "measured-sd-derived", go["status"], go["source"],
                       "SD not published; CV of go-go in the 3D Facial Norms (F)"))
    else:
        ps = float(f_ps["mean_mm"]) * hk_ps["M"] / hk_ps["F"]
        out.append(row("M", "ps_pi", round(ps, 2), round(ps * hk_sd["M"] / hk_ps["M"], 2), "", "caliper", "derived",
                       "VERIFIED-secondary (derived)", f_ps["source"],
                       "no male ps-pi row: Farkas NAW female 10.9 x the male/female ratio of ps-pi in Hong Kong "
                       "Chinese (Jayaratne 2013, both eyes); SD from that sample's male CV"))
        li = float(f_li["mean_mm"]) * dfn_li["M"] / dfn_li["F"]
        out.append(row("M", "sto_li", round(li, 2), round(li * cv(rows, "sto-li (li-sti)", "M"), 2), "", "caliper", "derived",
                       "VERIFIED-secondary (derived)", f_li["source"],
                       "no male sto-li row: Farkas NAW female 9.4 x the male/female ratio in the 3D Facial Norms; "
                       "SD from the 3DFN male CV"))
        out.append(measured(rows, "tr-n", "M", "tr_n"))
        out.append(measured(rows, "sto-gn (sto-me)", "M", "sto_gn"))
        f_go = float(find(rows, "go-go", "F", FARKAS)["mean_mm"])
        dfn_go = {s: float(find(rows, "go-go", s, DFN)["mean_mm"]) for s in "MF"}
        go = f_go * dfn_go["M"] / dfn_go["F"]
        out.append(row("M", "go_go", round(go, 2), round(go * cv(rows, "go-go", "M"), 2), "", "caliper", "derived",
                       "VERIFIED-secondary (derived)", find(rows, "go-go", "F", FARKAS)["source"],
                       "the male Farkas go-go row is marked an estimate: Farkas NAW female 91.1 x the male/female "
                       "ratio in the 3D Facial Norms; SD from the 3DFN male CV"))
    return out


def brow_height(rows, sex):
    r = next(x for x in rows if x["measurement"] == "eyebrow: brow lower margin above lateral canthus")
    mean = float(r["mean_mm"])
    return row(sex, "n_se", mean, round(mean * 0.10, 2), r["n"], r["method"], "inferred",
               r["status"] + " (inferred)", r["source"],
               "no norm for the nasion's height above the canthal line. Paper Table 3.1 puts the brow's lowest "
               "level at n's height, so n-se is taken as the brow's published height above the lateral canthus "
               "(women 18-30, 3D); the same value for men (no male figure); SD assumed 10% of the mean")


def main() -> None:
    rows = build(load(Path(sys.argv[1])))
    writer = csv.DictWriter(sys.stdout, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)


if __name__ == "__main__":
    main()
