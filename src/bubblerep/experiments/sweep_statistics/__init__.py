"""The sweep-statistics stage (workflow/rules/sweep_statistics.smk): the findings judged on many seeds.

Empty on purpose: importing one stage imports no other (each rule's code hash covers its own stage).
"""
