"""The maps stage (workflow/rules/maps.smk): the velocity maps (Fig. 7) and the predictability horizon.

Empty on purpose: importing one stage imports no other (each rule's code hash covers its own stage).
"""
