# Command-line module: replays a recorded sequence over OpenIGTLink, as a PLUS server does.
uraft_add_cli_module(URAFTReplayServer LIBRARIES URAFTLive URAFTCommon)
