# Sourced by the HDDL benchmark scripts (from the repository's root): sets `verifier`, the
# pandaPIparser that checks plans (`-V`): $PANDAPIPARSER, default
# /work/tools-build/pandaPIparser; a script treats one that is not executable as absent.
verifier=${PANDAPIPARSER:-/work/tools-build/pandaPIparser}
# The build script's folder names the program inside it (a folder is "executable" too).
if [ -d "$verifier" ]; then verifier=$verifier/pandaPIparser; fi
