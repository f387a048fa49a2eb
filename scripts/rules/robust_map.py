"""Rule robust_map: the k x c comfort map recomputed on the ranking model (speed and load medians)."""

from forkride.compare.robust import robust_kc_map
from forkride.pipeline.jsonio import write_json
from forkride.pipeline.stages import configure_logging, reference_tire
from forkride.study import Parametric, Ranking

configure_logging(snakemake.log[0])
p = snakemake.params
par, ranking = Parametric.coerce(p.parametric), Ranking.coerce(p.ranking)
res = robust_kc_map(reference_tire(p.reference_tires, "front"), reference_tire(p.reference_tires, "rear"),
                    vehicle=p.vehicle, ranking=ranking, k_range=par.map_k_range_n_per_m,
                    c_range=par.map_c_range_n_s_per_m, points=ranking.map_points, rigid=p.rigid)
write_json(snakemake.output[0], res, schema="forkride.robust_kc_map")
