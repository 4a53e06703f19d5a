"""The robustness stage (workflow/rules/robustness.smk): the policies under perturbations, universal control.

Empty on purpose: importing one stage imports no other (each rule's code hash covers its own stage).
"""
