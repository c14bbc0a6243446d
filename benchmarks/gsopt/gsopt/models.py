# Minimal stand-in for gsopt.models (which needs brahe): only what milp_objectives / milp_constraints import.
class OptimizationWindow:
    def __init__(self, opt_start, opt_end, sim_start, sim_end):
        self.opt_start, self.opt_end, self.sim_start, self.sim_end = opt_start, opt_end, sim_start, sim_end
        self.T_opt = opt_end - opt_start
        self.T_sim = sim_end - sim_start

    @property
    def sim_duration(self):
        return self.sim_end - self.sim_start
