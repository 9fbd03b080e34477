"""Discrete element method: the contact law, the rigid bumpy bed, the bounce of a sphere
on it, and the impact-shot experiment."""
