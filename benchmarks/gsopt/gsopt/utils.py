# Minimal stand-in for gsopt.utils: the timing decorator the MILP classes use.
def time_milp_generation(func):
    return func
