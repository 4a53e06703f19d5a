"""The sweep stage (workflow/rules/sweep.smk): the paper's networks, their curves and findings, the case-study policy.

Empty on purpose: importing one stage imports no other (each rule's code hash covers its own stage).
"""
