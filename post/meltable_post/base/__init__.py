"""The bottom layer: what every layer of meltable_post shares (command-line
parser and errors, atomic result files, the repository and how runs are
launched, the package version)."""
