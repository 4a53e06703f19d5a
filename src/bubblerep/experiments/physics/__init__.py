"""The physics stage (workflow/rules/physics.smk): the linear theory (Fig. 1) and the bifurcation diagrams (Fig. 2).

Empty on purpose: importing one stage imports no other (each rule's code hash covers its own stage).
"""
