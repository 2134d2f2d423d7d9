import slungload as sl
p = sl.Params.sadr2014()
# a long flight in flat memory: window after window, each window a SimResult of its own
from slungload.sim import prepare_flight             # takes what simulate takes
from slungload.metrics import MetricsAccumulator
acc = MetricsAccumulator()
for piece in prepare_flight(p, "mba", sl.trajectories.Circle(), 600.0).windows(20_000):
    acc.add(piece)                                     # the same samples as simulate(...)
print(acc.result()["max_swing_deg"])                         # the metrics of the whole flight
